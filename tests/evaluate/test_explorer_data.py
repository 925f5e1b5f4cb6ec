"""The explorer page's data: step views (convention keys and older records), buffer fates,
summaries, packing, and the page file itself."""

from __future__ import annotations

import json
import re

from omegaconf import OmegaConf

from helpers.shipped import shipped
from swiftsage.evaluate.explorer import write_explorer
from swiftsage.evaluate.explorer.data import (
    episode_detail,
    episode_summary,
    representative,
    step_view,
    unpack,
)
from swiftsage.evaluate.explorer.page import PLACEHOLDER
from swiftsage.evaluate.explorer.tags import TagRules
from swiftsage.evaluate.play.records import EpisodeLog, EpisodeRecord, StepLog, TrialRecord

CALL = {
    "model": "m",
    "prompt_tokens": 900,
    "completion_tokens": 20,
    "latency_s": 0.1,
    "cost_usd": 0.002,
    "cached": False,
    "attempts": 1,
}


def swift(action, valid, score=0, reward=0):
    cands = ("open door", action)
    return StepLog(
        action,
        action,
        "ok",
        score,
        reward,
        "swift",
        info={"candidates_valid": valid},
        candidates=cands,
    )


def sage_call():
    info = {
        "sage_call": True,
        "reason": "stuck",
        "switch_reason": "stuck",
        "buffer": 3,
        "dropped": 0,
        "skipped": 0,
        "plan": "A1: find the bowl.",
        "buffer_actions": ["go to kitchen", "look at bowl", "pick up bowl"],
        "buffer_event": "repaired",
        "buffer_from": "go to kitchen",
    }
    return StepLog(
        "teleport to kitchen",
        "teleport to kitchen",
        "You teleport to the kitchen.",
        8,
        8,
        "sage",
        (CALL, CALL),
        info,
    )


def buffered(action, **info):
    return StepLog(action, action, "ok", 8, 0, "sage", info={"buffer_event": "ran", **info})


def episode(steps, **extra):
    return EpisodeRecord(
        "4-2", 3, "swiftsage", "h", "finished", steps[-1].score, tuple(steps), **extra
    )


def test_a_step_view_reads_the_convention_keys():
    view = step_view(swift("go to hallway", [False, True]), trial=0)
    assert view["candidates"] == [["open door", False], ["go to hallway", True]]
    call = step_view(sage_call(), trial=0)
    assert call["switch_reason"] == "stuck" and call["plan"] == "A1: find the bowl."
    assert call["buffer"] == ["go to kitchen", "look at bowl", "pick up bowl"]
    assert (call["buffer_event"], call["buffer_from"]) == ("repaired", "go to kitchen")
    assert [c["prompt_tokens"] for c in call["calls"]] == [900, 900]
    assert "other" not in call and "executed" not in call  # empty, and the same as the action


def test_older_records_fall_back_gracefully():
    old_call = StepLog(
        "teleport to kitchen",
        "teleport to kitchen",
        "ok",
        8,
        8,
        "sage",
        (CALL,),
        {"sage_call": True, "reason": "invalid", "buffer": 2, "dropped": 0},
    )
    view = step_view(old_call, trial=0)
    assert view["switch_reason"] == "invalid" and "buffer" not in view
    assert view["buffer_size"] == 2 and "plan" not in view
    assert (view["score"], view["reward"], view["trial"]) == (8, 8, 0)
    old_buffered = StepLog("look at bowl", "look at bowl", "a bowl", 8, 0, "sage")
    assert step_view(old_buffered, trial=0)["buffer_event"] == "ran"
    old_swift = StepLog(
        "go to hallway",
        "go to hallway",
        "ok",
        0,
        0,
        "swift",
        info={"valid": True},
        candidates=("open door", "go to hallway"),
    )
    assert step_view(old_swift, 0)["candidates"] == [["open door", False], ["go to hallway", True]]
    baseline = StepLog(
        "look around",
        "look around",
        "ok",
        0,
        0,
        "react",
        info={"generated": "look arund", "edit_distance": 1},
    )
    assert step_view(baseline, 0)["other"] == {"generated": "look arund", "edit_distance": 1}
    assert "candidates" not in step_view(baseline, 0)
    assert step_view(baseline, 0)["score"] == 0


def test_the_buffer_fates_follow_the_steps_after_the_call():
    steps = [
        swift("go to hallway", [False, True]),
        sage_call(),  # ran "go to kitchen" repaired as teleport
        buffered("look at bowl"),
        StepLog(
            "inventory", "inventory", "ok", 8, 0, "swift", info={"buffer_dropped": ["pick up bowl"]}
        ),
    ]
    detail = episode_detail(episode(steps))
    fates = detail["steps"][1]["buffer_fates"]
    assert fates == [
        ["go to kitchen", "repaired", 2],
        ["look at bowl", "ran", 3],
        ["pick up bowl", "dropped", 4],
    ]
    cut = episode_detail(episode(steps[:2]))
    assert cut["steps"][1]["buffer_fates"][2] == ["pick up bowl", "unused", None]


def test_trials_and_the_summary():
    steps = [swift("go to hallway", [True, True], 0), sage_call(), buffered("look at bowl")]
    rec = episode(
        steps, trials=(TrialRecord(0, 1, (CALL,), {"reflection": "go faster"}), TrialRecord(8, 2))
    )
    detail = episode_detail(rec)
    assert [s["trial"] for s in detail["steps"]] == [0, 1, 1]
    assert detail["trials"][0]["reflection"] == "go faster"
    summary = episode_summary(rec, TagRules.from_config(shipped().explorer, step_limit=300))
    assert summary["modules"] == {"swift": 1, "sage": 2} and summary["mix"] == "sage+swift"
    assert summary["tokens"] == 3 * 920 and summary["cost_usd"] == 0.006
    assert (summary["length_class"], summary["steps"], summary["tags"]) == ("S", 3, [])


def test_one_record_per_episode_prefers_the_finished_one():
    ok = episode([swift("go to hallway", [True, True])])
    err = EpisodeRecord("4-2", 3, "swiftsage", "h", "error", 0, (), error="boom")
    other = EpisodeRecord("1-1", 0, "swiftsage", "h", "error", 0, (), error="boom")
    assert representative([err, ok, err]) == [ok]
    chosen = representative([err, ok, err, other])
    assert [(r.task_id, r.status) for r in chosen] == [("1-1", "error"), ("4-2", "finished")]


def test_the_page_embeds_every_episode_and_escapes_markup(tmp_path):
    folder = tmp_path / "runs" / "swiftsage" / "abcdef123456"
    folder.mkdir(parents=True)
    (folder / "config.yaml").write_text(
        OmegaConf.to_yaml({"agent": {"name": "swiftsage"}, "eval": {"step_limit": 300}})
    )
    hostile = StepLog("look around", "look around", "a </script><b>room</b>", 0, 0, "swift")
    log = EpisodeLog(folder / "episodes.jsonl")
    log.append(episode([swift("go to hallway", [True, True]), hostile]))
    log.append(EpisodeRecord("7-1", 2, "swiftsage", "h", "error", 0, (), error="E: </script>"))
    page = write_explorer(folder, shipped().explorer).read_text()
    assert page.count("</script>") == 2 and PLACEHOLDER not in page
    payload = re.search(r'id="explorer-data" type="application/json">(.*?)</script>', page, re.S)
    data = json.loads(payload.group(1))
    [run] = data["runs"]
    assert run["label"] == "swiftsage@abcdef" and run["step_limit"] == 300
    ep, failed = run["episodes"]
    assert failed["tags"] == [{"name": "error", "step": None, "detail": "E: </script>"}]
    steps = unpack(ep["detail"])["steps"]
    assert steps[1]["observation"] == "a </script><b>room</b>"
    assert data["colours"]["swift"] == "#2563eb" and "loop" in data["tag_labels"]


def _swift_step(action, candidates, valid, **info):
    info = {"candidates_valid": valid, **info}
    return StepLog(action, action, "", 0, 0, "swift", info=info, candidates=tuple(candidates))


def test_the_explorer_names_who_chose_each_step():
    from swiftsage.evaluate.explorer.data import chosen_by

    assert chosen_by(_swift_step("open door", ["open door", "x"], [True, False])) == "swift"
    fallback = _swift_step("look around", ["a", "b"], [False, False], sage_call=True)
    assert chosen_by(fallback) == "fallback: look around"  # not "swift"
    assert (
        chosen_by(_swift_step("a", ["a", "b"], [False, False])) == "fallback: an invalid candidate"
    )
    assert (
        chosen_by(_swift_step("a", ["a"], [True], sage_call=True))
        == "swift (Sage gave nothing usable)"
    )
    sage = StepLog("go to kitchen", "go to kitchen", "", 0, 0, "sage", info={"sage_call": True})
    assert chosen_by(sage) == "sage"
    buffered = StepLog("look", "look", "", 0, 0, "sage", info={"buffer_event": "ran"})
    assert chosen_by(buffered) == "sage (buffer)"


def test_each_dropped_buffer_entry_gets_a_reason_and_the_end_is_explained():
    from swiftsage.evaluate.explorer.data import dropped_reasons, end_reason

    info = {"sage_call": True, "skipped": 1, "buffer_dropped": ["x", "y"]}
    call = StepLog("a", "a", "", 0, 0, "sage", info=info)
    assert dropped_reasons({}, call) == [["x", "not a valid action here"],
                                         ["y", "the rest of the buffer was given up"]]  # fmt: skip
    ran = StepLog("b", "b", "", 0, 0, "sage", info={"buffer_event": "ran", "buffer_dropped": ["z"]})
    assert dropped_reasons({"buffer_event": "ran"}, ran) == [["z", "not a valid action here"]]
    steps = [StepLog("a", "a", "", 10, 10, "swift")] * 29
    record = EpisodeRecord("4-2", 225, "swiftsage", "h", "finished", 10, tuple(steps))
    assert end_reason(record, 30).startswith("the simulator ended it after 29 of 30 steps")
    assert end_reason(record, 29) == "the step limit (29 steps)"
