"""``python run.py +experiment=quickstart`` end to end, in a subprocess, with tiny settings."""

import subprocess
import sys

import pytest

from helpers.llm_server import Reply
from helpers.paths import ROOT

pytestmark = pytest.mark.integration


def test_the_quickstart_runs_the_whole_loop(llm_server, tmp_path):
    def respond(body):
        if "Action 1:" in body["messages"][-1]["content"]:
            return Reply("Action 1: TELEPORT(kitchen)\nAction 2: LOOK(bowl)")
        return Reply("A1: a bowl. A4: go to the kitchen. A5: none.")

    llm_server.responder = respond
    tiny = [
        "trainer.max_steps=8", "model.train.val_every_n_steps=4", "eval.tasks=[4-2]",
        "eval.variations_per_task=1", "eval.step_limit=10",
        # the scripted server stands in for the offline SmolLM2 (its own test is slow)
        "llm=vllm", "llm.model=openai/scripted", f"llm.api_base={llm_server.base_url}",
        f"paths.artifacts={tmp_path}/artifacts", f"paths.outputs={tmp_path}/outputs",
    ]  # fmt: skip
    proc = quickstart(tiny)
    assert proc.stdout.count("episodes played") == 3
    runs = tmp_path / "outputs" / "runs"
    assert {p.name for p in runs.iterdir()} == {"oracle", "swift_only", "swiftsage"}
    assert list(runs.glob("swiftsage/*/trajectories.png"))
    # the runs side by side, labelled by what distinguishes them
    assert "| Task | agent=oracle" in proc.stdout and "| agent=swiftsage" in proc.stdout
    assert llm_server.count >= 2
    # every stage timed, the table of every job's stages last
    for stage in ("prepare", "train", "evaluate oracle", "evaluate swiftsage"):
        assert f"[stage] {stage}: " in proc.stdout
    table = proc.stdout.rpartition("Stages of every job")[2]
    assert "| quickstart=swift_only | train | " in table and "| total |" in table

    # a second run reuses every stage
    calls = llm_server.count
    again = quickstart(tiny).stdout.rpartition("Stages of every job")[2]
    rows = [line for line in again.splitlines() if line.startswith("| quickstart=")]
    assert len(rows) == 7 and all(row.endswith("| reused |") for row in rows), again
    assert llm_server.count == calls


def quickstart(overrides: list[str]) -> subprocess.CompletedProcess:
    proc = subprocess.run(
        [sys.executable, "run.py", "+experiment=quickstart", *overrides], cwd=ROOT,
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    return proc
