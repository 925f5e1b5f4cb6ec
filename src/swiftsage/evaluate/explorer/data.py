"""The explorer page's data: one summary per episode, and each episode's steps in detail.

Steps are read through the ``Decision.info`` convention (``candidates_valid``,
``switch_reason``, ``plan``, ``buffer_actions``, ``buffer_event``, ``buffer_from``,
``buffer_dropped``) with fallbacks for records written before it (``reason``, a ``buffer``
count, a Sage step without ``sage_call`` counts as a buffered action that ran). A step's
remaining ``info`` keys are kept as they are under ``other``.
"""

from __future__ import annotations

import base64
import gzip
import json
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

from swiftsage.evaluate.explorer.tags import TAG_LABELS, TagRules, episode_tags, trial_spans
from swiftsage.evaluate.play.records import EpisodeRecord, StepLog
from swiftsage.tasks import TASK_IDS, get_task

# the info keys the step view shows in their own columns
SHOWN_INFO = (
    "candidates_valid", "switch_reason", "reason", "plan", "buffer_actions", "buffer",
    "buffer_event", "buffer_from", "buffer_dropped", "dropped", "skipped", "sage_call",
    "ambiguity", "ambiguity_choice",
)  # fmt: skip


def _call_view(call: dict[str, Any]) -> dict[str, Any]:
    return {
        "model": call.get("model", ""),
        "prompt_tokens": int(call.get("prompt_tokens", 0)),
        "completion_tokens": int(call.get("completion_tokens", 0)),
        "cost_usd": call.get("cost_usd"),
        "cached": bool(call.get("cached", False)),
    }


def _buffer_event(step: StepLog) -> str | None:
    if "buffer_event" in step.info:
        return step.info["buffer_event"]
    if step.module == "sage" and not step.info.get("sage_call"):
        return "ran"  # older records: a Sage step without a call came from the buffer
    return None


def _compact(view: dict[str, Any]) -> dict[str, Any]:
    """``view`` without its empty fields (``None``, ``False``, empty) and with ``executed``
    only where it differs from ``action``: the page fills them back in."""
    if view["executed"] == view["action"]:
        del view["executed"]
    empty = (None, False)
    return {
        k: v
        for k, v in view.items()
        if not (any(v is e for e in empty) or (isinstance(v, list | dict | str) and not v))
    }


def chosen_by(step: StepLog) -> str:
    """Who really chose the step, from its module and ``info``: ``sage`` (a fresh plan or
    its buffer), ``swift``, or a named fallback or rule where neither did (an action none
    of Swift's valid candidates gave, e.g. ``look around`` after Sage gave nothing)."""
    info = step.info
    if "sbert_fallback" in info:
        return "fallback: SBERT ranker"
    if step.module == "sage":
        return "sage" if info.get("sage_call") else "sage (buffer)"
    if step.module != "swift":
        return step.module
    valid = info.get("candidates_valid")
    chosen = [
        ok for text, ok in zip(step.candidates, valid or (), strict=False) if text == step.action
    ]
    if step.candidates and step.action not in step.candidates:
        return f"fallback: {step.action}"
    if valid is not None and chosen and not any(chosen):
        return "fallback: an invalid candidate"
    if info.get("sage_call"):
        return "swift (Sage gave nothing usable)"
    return "swift"


def dropped_reasons(view: dict[str, Any], step: StepLog) -> list[list[str]]:
    """``[entry, reason]`` for each buffered action dropped before this step: an entry
    skipped at the buffer's head because it was not valid here (the step then ran a later
    one, or a Sage call counted it as skipped), else dropped with the rest of the buffer
    (its failure limit reached, or Swift took over)."""
    dropped = list(step.info.get("buffer_dropped", ()))
    skipped = int(step.info.get("skipped", 0) or 0)
    ran_later = bool(view.get("buffer_event"))
    reasons = []
    for i, entry in enumerate(dropped):
        invalid = i < skipped or (ran_later and not step.info.get("sage_call"))
        why = "not a valid action here" if invalid else "the rest of the buffer was given up"
        reasons.append([entry, why])
    return reasons


def end_reason(record: EpisodeRecord, step_limit: int | None) -> str:
    """Why the episode ended, from its record: the agent's own reason, an error, the task
    done, a fatal −100, the step limit, or the simulator's end (e.g. its move limit)."""
    if record.end_reason:
        return f"the agent ended it: {record.end_reason}"
    if record.status == "error":
        last = (record.error or "").strip().splitlines()
        return f"an error: {last[-1] if last else 'unknown'}"
    scores = [s.score for s in record.steps]
    if scores and scores[-1] >= 100:
        return "the task was completed (score 100)"
    if scores and scores[-1] < 0:
        return "a fatal action (score −100)"
    if step_limit is None:
        return f"the simulator or the step limit, after {len(record.steps)} steps"
    if len(record.steps) >= step_limit:
        return f"the step limit ({step_limit} steps)"
    return (
        f"the simulator ended it after {len(record.steps)} of {step_limit} steps (its move "
        "limit counts the simulator's own moves too)"
    )


def step_view(step: StepLog, trial: int) -> dict[str, Any]:
    """What the step table shows of one step (empty fields left out, see :func:`_compact`)."""
    info = step.info
    valid = info.get("candidates_valid")
    if valid is None and "valid" in info and step.candidates:  # Swift-only's older flag
        valid = [c == step.action and bool(info["valid"]) for c in step.candidates]
    candidates = [
        [text, None if valid is None or i >= len(valid) else bool(valid[i])]
        for i, text in enumerate(step.candidates)
    ]
    buffer = info.get("buffer_actions")
    return _compact(
        {
            "action": step.action,
            "executed": step.executed,
            "observation": step.observation,
            "score": step.score,
            "reward": step.reward,
            "module": step.module,
            "chosen_by": chosen_by(step),
            "trial": trial,
            "candidates": candidates,
            "sage_call": bool(info.get("sage_call")),
            "switch_reason": step.switch_reason,
            "plan": info.get("plan"),
            "buffer": list(buffer) if buffer is not None else None,
            "buffer_size": len(buffer) if buffer is not None else info.get("buffer"),
            "buffer_event": _buffer_event(step),
            "buffer_from": info.get("buffer_from"),
            "buffer_dropped": list(info.get("buffer_dropped", ())),
            "ambiguity": info.get("ambiguity"),
            "ambiguity_choice": info.get("ambiguity_choice"),
            "calls": [_call_view(c) for c in step.llm_calls],
            "other": {k: v for k, v in info.items() if k not in SHOWN_INFO},
        }
    )


def _cost(calls: Iterable[dict[str, Any]]) -> float | None:
    costs = [c.get("cost_usd") for c in calls]
    known = [float(c) for c in costs if c is not None]
    return sum(known) if known else None


def module_mix(steps: Sequence[StepLog]) -> str:
    """The modules that acted, e.g. ``sage+swift`` (sorted), or ``none``."""
    return "+".join(sorted({s.module for s in steps})) or "none"


def mark_buffer_fates(views: list[dict[str, Any]]) -> None:
    """Add ``buffer_fates`` to each Sage call's step: ``[action, fate, step]`` per buffered
    action, fate one of the ``buffer_event`` values, ``dropped`` or ``unused``."""
    for i, view in enumerate(views):
        if not view.get("sage_call") or "buffer" not in view:
            continue
        fates: list[list[Any]] = [[action, "unused", None] for action in view["buffer"]]
        pending = list(range(len(fates)))
        for j in range(i, len(views)):
            step = views[j]
            if j > i and step.get("sage_call"):
                break
            for dropped in step.get("buffer_dropped", ()):
                k = next((k for k in pending if fates[k][0] == dropped), None)
                if k is not None:
                    fates[k][1:] = ["dropped", j + 1]
                    pending.remove(k)
            if step.get("buffer_event") and pending:
                source = step.get("buffer_from", step["action"])
                k = next((k for k in pending if fates[k][0] == source), pending[0])
                fates[k][1:] = [step["buffer_event"], j + 1]
                pending.remove(k)
        view["buffer_fates"] = fates


def episode_detail(record: EpisodeRecord, step_limit: int | None = None,
                   goal: str | None = None) -> dict[str, Any]:  # fmt: skip
    """The steps, trials and error of one episode, why it ended, and its goal."""
    trial_of = [0] * len(record.steps)
    for number, (start, end, _) in enumerate(trial_spans(record)):
        trial_of[start:end] = [number] * (end - start)
    trials = [
        {
            "score": t.score,
            "steps": t.steps,
            "reflection": t.info.get("reflection"),
            "end_episode": t.info.get("end_episode"),
            "calls": [_call_view(c) for c in t.llm_calls],
        }
        for t in record.trials
    ]
    views = [step_view(s, trial_of[i]) for i, s in enumerate(record.steps)]
    for view, step in zip(views, record.steps, strict=True):
        reasons = dropped_reasons(view, step)
        if reasons:
            view["dropped_reasons"] = reasons
    mark_buffer_fates(views)
    return {
        "steps": views,
        "trials": trials,
        "error": record.error,
        "end_reason": record.end_reason,
        "ended": end_reason(record, step_limit),
        "goal": goal,
    }


def episode_summary(record: EpisodeRecord, rules: TagRules) -> dict[str, Any]:
    """One cell of the run view: identity, outcome, cost, modules, tags."""
    calls = [c for s in record.steps for c in s.llm_calls]
    calls += [c for t in record.trials for c in t.llm_calls]
    modules: dict[str, int] = {}
    for step in record.steps:
        modules[step.module] = modules.get(step.module, 0) + 1
    return {
        "task": record.task_id,
        "variation": record.variation,
        "length_class": get_task(record.task_id).length_class,
        "status": record.status,
        "score": record.score,
        "steps": len(record.steps),
        "tokens": record.tokens,
        "cost_usd": _cost(calls),
        "seconds": round(record.seconds, 2),
        "modules": modules,
        "mix": module_mix(record.steps),
        "tags": [t.to_dict() for t in episode_tags(record, rules)],
    }


def pack(data: Any) -> str:
    """JSON, gzipped and base64-encoded: the page decompresses it when it is opened."""
    raw = json.dumps(data, separators=(",", ":"), ensure_ascii=False).encode()
    return base64.b64encode(gzip.compress(raw, compresslevel=9, mtime=0)).decode("ascii")


def unpack(blob: str) -> Any:
    """The inverse of :func:`pack` (for tests and tools)."""
    return json.loads(gzip.decompress(base64.b64decode(blob)))


def representative(records: Iterable[EpisodeRecord]) -> list[EpisodeRecord]:
    """One record per episode, in task order: the first finished one, else the last error."""
    chosen: dict[tuple[str, int], EpisodeRecord] = {}
    for record in records:
        key = (record.task_id, record.variation)
        held = chosen.get(key)
        if held is None or held.status == "error":
            chosen[key] = record
    return sorted(chosen.values(), key=lambda r: (TASK_IDS.index(r.task_id), r.variation))


@dataclass(frozen=True)
class RunData:
    """One run of the page: a label, its step limit and one record per episode."""

    label: str
    agent: str
    folder: str
    step_limit: int
    records: tuple[EpisodeRecord, ...]
    goals: dict[tuple[str, int], str] = field(default_factory=dict)  # the task descriptions

    def to_page(self, rules: TagRules) -> dict[str, Any]:
        rules = replace(rules, step_limit=self.step_limit)
        episodes = []
        for record in self.records:
            summary = episode_summary(record, rules)
            goal = self.goals.get((record.task_id, record.variation))
            summary["detail"] = pack(episode_detail(record, self.step_limit, goal))
            episodes.append(summary)
        return {"label": self.label, "agent": self.agent, "folder": self.folder,
                "step_limit": self.step_limit, "episodes": episodes}  # fmt: skip


def page_data(
    runs: Sequence[RunData], rules: TagRules, colours: dict[str, str], title: str
) -> dict[str, Any]:
    """Everything the page embeds; ``runs[0]`` is the one it opens on."""
    return {
        "title": title,
        "colours": dict(colours),
        "tag_labels": TAG_LABELS,
        "runs": [run.to_page(rules) for run in runs],
    }
