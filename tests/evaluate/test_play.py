"""``python run.py recipe=play``, driven through a pseudo-terminal along a gold path to 100."""

import os
import sys

import pexpect
import pytest

from helpers.paths import ROOT
from recipes.bundle import bundle_run
from recipes.play import play
from swiftsage.agents.factory import agent_factory
from swiftsage.errors import ConfigError
from swiftsage.evaluate.play.records import RunRecords
from swiftsage.tasks import get_task


def _gold_path(session, task_id: str) -> tuple[int, list[str]]:
    """The first test variation of ``task_id`` and its gold path under ``easy``."""
    task = get_task(task_id)
    session.load(task, 0)
    variation = session.split_variations("test")[0]
    session.load(task, variation, simplifications="easy", gold_path=True)
    return variation, session.gold_actions()


def _spawn(*overrides: str) -> pexpect.spawn:
    env = {**os.environ, "PROMPT_TOOLKIT_NO_CPR": "1", "TERM": "xterm", "COLUMNS": "200"}
    return pexpect.spawn(sys.executable, ["run.py", "recipe=play", *overrides], cwd=str(ROOT),
                         env=env, encoding="utf-8", timeout=180, dimensions=(50, 200))  # fmt: skip


@pytest.mark.integration
def test_a_person_plays_the_gold_path_to_100_with_undo(session, tmp_path):
    variation, gold = _gold_path(session, "4-2")
    out = tmp_path / "outputs"
    child = _spawn("eval.tasks=[4-2]", "eval.step_limit=40", "env.num_workers=1",
                   "logger=none", f"paths.outputs={out}", "progress=false")  # fmt: skip
    child.expect(f"variation {variation}")
    child.expect("Score: 0  Moves: 0")
    for command, shown in [("help", "take back the last action"), ("valid", "look around"),
                           ("inventory", "In your inventory")]:  # fmt: skip
        child.sendline(command)
        child.expect(shown)
    child.sendline("eat the moon")  # taken back below
    child.expect("Step: 1/40")
    child.sendline("undo")
    child.expect("Undid 'eat the moon'")
    child.expect("Step: 0/40")
    assert "look around" in gold
    for action in gold:
        if action == "look around":  # Tab completes it from the valid actions
            child.send("look ar\t")
            child.expect("look around")
        child.sendline("" if action == "look around" else action)
        child.expect(r"Score: (-?\d+)  Moves: \d+  Step: \d+/40")
    assert child.match.group(1) == "100"
    child.expect(r"Episode over \(the task is done\): score 100")
    child.expect("Recorded 4-2 variation")
    child.expect(pexpect.EOF)
    child.close()
    assert child.exitstatus == 0

    (folder,) = (out / "runs" / "human").iterdir()
    (record,) = RunRecords(folder).finished().values()
    assert (record.task_id, record.variation, record.agent, record.score) == (
        "4-2", variation, "human", 100
    )  # fmt: skip
    assert [s.executed for s in record.steps] == gold  # the undone step is gone
    assert {s.module for s in record.steps} == {"human"}
    assert (folder / "explorer.html").exists() and (folder / "config.yaml").exists()
    assert "| 4-2 |" in (folder / "results.md").read_text()
    assert bundle_run(folder, tmp_path / "bundle.tar.gz").episodes == 1


def test_play_refuses_a_protocol_of_several_tasks(compose_cfg, tmp_path):
    cfg = compose_cfg("recipe=play", "agent=human", "eval.tasks=[4-2,7-1]",
                      f"paths.outputs={tmp_path}")  # fmt: skip
    with pytest.raises(ConfigError, match=r"plays one task, eval/ names 2: choose it with"):
        play(cfg, tmp_path / "hydra")


def test_the_evaluation_runner_refuses_agent_human(compose_run):
    human = compose_run("recipe=evaluate", "agent=human").agent
    make_agent = agent_factory(human, {})
    with pytest.raises(ConfigError, match="agent=human is a person at a terminal: play with"):
        make_agent()
