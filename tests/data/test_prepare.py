"""The prepare recipe end to end on the real simulator (data=tiny)."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from datasets import load_from_disk

from helpers.paths import ROOT
from recipes.prepare import prepare
from swiftsage.config.paths import trajectory_store_dir
from swiftsage.config.run import RunConfig
from swiftsage.data.build import build_dataset
from swiftsage.data.formats import V4Formatter
from swiftsage.data.selection import StepFilter
from swiftsage.data.trajectories import TrajectoryStore

pytestmark = pytest.mark.integration


PAPER_FILTER = StepFilter(("look around",), ("close door",))  # data=paper's downsample


@pytest.fixture(scope="module")
def tiny(compose_cfg, tmp_path_factory):
    """An uninterrupted ``prepare`` of data=tiny, shared by the tests below."""
    artifacts = tmp_path_factory.mktemp("artifacts")
    cfg = compose_cfg("data=tiny", f"paths.artifacts={artifacts}", "progress=false")
    prepared = prepare(cfg, artifacts / "run")
    return cfg, artifacts, prepared


def test_tiny_dataset_has_the_expected_fields_and_counts(tiny):
    cfg, artifacts, prepared = tiny
    assert prepared.path == RunConfig.of(cfg).dataset
    dataset = load_from_disk(str(prepared.path / "dataset"))
    assert list(dataset) == ["train", "dev"]
    assert dataset["train"].column_names == ["input", "target", "task_id", "variation", "step"]
    assert set(dataset["train"]["task_id"]) == {"4-2", "7-1", "6-2"}
    assert "look around" not in dataset["train"]["target"]
    assert all(
        x.endswith(" What action should you do next? </s> ") for x in dataset["dev"]["input"]
    )
    report = prepared.report
    assert report.selected == 18 and report.collected == 18 and not report.errors
    assert not report.incomplete
    table = (prepared.path / "stats.md").read_text()
    assert f"**{len(dataset['train']):,}**" in table and "| 4-2 | S | 4 | 2 |" in table
    assert (artifacts / "run" / "stats.md").read_text() == table


def test_every_trajectory_reached_100_and_records_the_state_before_each_action(tiny):
    cfg, _, _ = tiny
    trajectories = list(TrajectoryStore(RunConfig.of(cfg).trajectories))
    assert len(trajectories) == 18
    for trajectory in trajectories:
        assert trajectory.status == "success" and trajectory.final_score == 100
        first = trajectory.steps[0]
        assert first.room and f"is called the {first.room}." in first.look
        assert trajectory.task_description.startswith("Your task is")


def test_a_second_run_reuses_the_dataset(tiny, compose_cfg):
    cfg, artifacts, prepared = tiny
    start = time.perf_counter()
    again = prepare(cfg, artifacts / "again")
    assert again.report is None and again.path == prepared.path
    assert time.perf_counter() - start < 5


def test_changing_k_reuses_the_collected_trajectories(tiny, compose_cfg):
    _, artifacts, prepared = tiny
    cfg = compose_cfg("data=tiny", "data.k=3", f"paths.artifacts={artifacts}", "progress=false")
    other = prepare(cfg, artifacts / "k3")
    assert other.path != prepared.path
    assert other.report.collected == 0 and other.report.already_done == 18
    assert "<extra_id_4>" not in "".join(other.dataset["train"]["input"])


def test_incomplete_replays_are_counted_and_left_out(tiny):
    cfg, _, _ = tiny
    store = TrajectoryStore(RunConfig.of(cfg).trajectories)
    trajectories = list(store)
    broken = trajectories[0].__class__(**{**trajectories[0].__dict__, "status": "incomplete"})
    selection = (
        {"4-2": {"train": [broken.variation]}}
        if broken.split == "train"
        else {broken.task_id: {broken.split: [broken.variation]}}
    )
    _, stats = build_dataset([broken], selection, V4Formatter(), PAPER_FILTER, 2)
    assert stats[0].incomplete == 1 and stats[0].train_examples == stats[0].dev_examples == 0


def _run(*overrides: str, **kwargs) -> subprocess.Popen:
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    return subprocess.Popen(
        [sys.executable, "run.py", *overrides],
        cwd=ROOT,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        **kwargs,
    )


def _shard_lines(root: Path) -> int:
    return sum(p.read_text().count("\n") for p in root.glob("trajectories/*/*/*.jsonl"))


def test_resume_after_a_kill_gives_the_same_shards(tiny, tmp_path):
    cfg, _, _ = tiny
    overrides = ("data=tiny", f"paths.artifacts={tmp_path}", f"paths.outputs={tmp_path}/out")
    killed = _run(*overrides, start_new_session=True)
    deadline = time.monotonic() + 120
    while _shard_lines(tmp_path) < 5 and time.monotonic() < deadline and killed.poll() is None:
        time.sleep(0.05)
    os.killpg(killed.pid, signal.SIGKILL)  # the run and its JVMs, mid-collection
    killed.wait()
    partial = _shard_lines(tmp_path)
    assert 5 <= partial < 18, "the kill should land mid-collection"

    resumed = _run(*overrides)
    out, err = resumed.communicate(timeout=300)
    assert resumed.returncode == 0, err

    typed = RunConfig.of(cfg)
    expected = typed.trajectories
    got = trajectory_store_dir(tmp_path, typed.data, typed.env)
    shards = sorted(p.relative_to(expected) for p in expected.glob("*/*.jsonl"))
    assert shards == sorted(p.relative_to(got) for p in got.glob("*/*.jsonl"))
    for shard in shards:
        assert (got / shard).read_text() == (expected / shard).read_text(), shard
    assert "#Vars train" in out


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("data.tasks=[4-2,11-1]", "unknown task '11-1'; valid task ids are: 1-1"),
        ("data.k=0", "data.k must be >= 1"),
        ('data.simplifications="easy,openDoors"', "'easy' must be used alone"),
    ],
)
def test_bad_input_is_one_clear_error_line(tmp_path, override, message):
    proc = _run(
        "data=tiny", override, f"paths.artifacts={tmp_path}", f"paths.outputs={tmp_path}/out"
    )
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 1
    assert message in err and "Traceback" not in err
