"""Results that do not mislead: labels name only settings that matter to a run, paired
diffs only pair runs of one protocol, categorical sweeps are not drawn as trends, protocol
cards speak of their own tasks, sweeps go where the README says, `make clean` keeps results."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from helpers.paths import CONF, ROOT
from helpers.tiers import COMPOSES_EVERY_OPTION
from swiftsage.evaluate.play.evaluation import protocol_card
from swiftsage.evaluate.play.records import EpisodeLog, EpisodeRecord, StepLog
from swiftsage.evaluate.results.report import distinguishing_labels, render_report
from swiftsage.evaluate.results.sweep import SweepPoint, ordered_axis
from swiftsage.evaluate.results.tables import Row


def _config(agent: str, llm: str, *, uses_llm: bool, uses_swift: bool) -> dict:
    return {"agent": {"name": agent, "uses_llm": uses_llm, "uses_swift": uses_swift},
            "llm": {"name": llm}, "model": {"name": "t5_tiny"}}  # fmt: skip


def test_labels_leave_out_the_llm_of_agents_without_one():
    configs = [
        _config("oracle", "gpt4", uses_llm=False, uses_swift=False),
        _config("swift_only", "gpt4", uses_llm=False, uses_swift=True),
        _config("swiftsage", "gpt4", uses_llm=True, uses_swift=True),
        _config("swiftsage", "gpt4o", uses_llm=True, uses_swift=True),
    ]
    labels = distinguishing_labels(configs, ["a", "b", "c", "d"])
    assert labels == ["agent=oracle", "agent=swift_only", "agent=swiftsage, llm=gpt4",
                      "agent=swiftsage, llm=gpt4o"]  # fmt: skip
    two = distinguishing_labels(configs[:3], ["a", "b", "c"])
    assert two == ["agent=oracle", "agent=swift_only", "agent=swiftsage"]


def _run(root: Path, name: str, step_limit: int, episodes: int) -> Path:
    folder = root / "runs" / name / "h"
    folder.mkdir(parents=True)
    config = {"agent": {"name": name, "uses_llm": False, "uses_swift": False, "step_limit": None},
              "eval": {"name": "smoke", "step_limit": step_limit}}  # fmt: skip
    (folder / "config.yaml").write_text(OmegaConf.to_yaml(OmegaConf.create(config)))
    log = EpisodeLog(folder / "episodes.jsonl")
    for variation in range(episodes):
        step = StepLog("look", "look", "", 50, 50, name)
        log.append(EpisodeRecord("4-2", variation, name, "h", "finished", 50, (step,)))
    return folder


def test_a_paired_diff_refuses_runs_of_different_step_limits(tmp_path):
    report = render_report([_run(tmp_path, "oracle", 30, 6), _run(tmp_path, "random", 10, 2)])
    assert (
        "Not paired: the runs were played under different protocols (step limit 30 vs 10)" in report
    )
    assert "| **Overall** |" not in report.split("paired by episode")[1]
    same = render_report(
        [_run(tmp_path / "b", "oracle", 30, 2), _run(tmp_path / "b", "random", 30, 2)]
    )
    assert "| **Overall** | 2 |" in same and "Not paired" not in same


def _point(key: str, value: str) -> SweepPoint:
    row = Row("Overall", "", 1, 50.0, None, 1.0, 0.0, 0.0, 0.0, None)
    return SweepPoint({key: value}, value, row)


def test_a_sweep_over_categories_is_not_drawn_as_a_line():
    assert ordered_axis([_point("agent", a) for a in ("oracle", "swift_only", "swiftsage")]) is None
    assert ordered_axis([_point("data.k", k) for k in ("1", "5", "10")]) == [1.0, 5.0, 10.0]


@COMPOSES_EVERY_OPTION
@pytest.mark.parametrize("protocol", sorted(p.stem for p in (CONF / "eval").glob("*.yaml")))
def test_a_protocol_card_mentions_only_its_own_tasks(compose_run, protocol):
    run = compose_run(f"eval={protocol}")
    tasks = list(run.eval.episodes) if run.eval.episodes else list(run.eval.tasks)
    card = protocol_card(run.eval, [(t, 0) for t in tasks])
    # (a sentence that says which tasks a protocol leaves out may name them)
    kept = " ".join(s for s in card.split(". ") if "leave out" not in s)
    mentioned = set(re.findall(r"\b(\d{1,2}-\d)\b", kept))
    assert mentioned <= set(tasks), f"{protocol}: {sorted(mentioned - set(tasks))}"


def test_sweeps_go_to_multirun_per_recipe():
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("config", overrides=["recipe=evaluate", "paths.outputs=OUT"],
                      return_hydra_config=True)  # fmt: skip
    assert cfg.hydra.sweep.dir == "OUT/multirun/evaluate"


def test_make_clean_keeps_results_and_another_target_removes_them():
    makefile = (ROOT / "Makefile").read_text()
    targets = dict(re.findall(r"^([a-z-]+):[^\n]*\n((?:\t[^\n]*\n)*)", makefile, re.M))
    assert "outputs" not in targets["clean"]
    assert "rm -rf outputs" in targets["clean-results"] and "echo" in targets["clean-results"]
