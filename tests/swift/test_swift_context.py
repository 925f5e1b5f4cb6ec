"""Swift's live-episode context is byte-identical to the prepared dataset's input."""

import pytest
from datasets import load_from_disk

from swiftsage.data.trajectories import TrajectoryStore
from swiftsage.env.records import StepRecord
from swiftsage.swift.context import ContextBuilder
from swiftsage.tasks import get_task


@pytest.fixture(scope="module")
def tiny(compose_run, prepared_tiny):
    cfg = compose_run("data=tiny", f"paths.artifacts={prepared_tiny}")
    data = load_from_disk(str(cfg.dataset / "dataset"))
    rows = {
        (split, row["task_id"], row["variation"], row["step"]): row["input"]
        for split, examples in data.items()
        for row in examples
    }
    store = TrajectoryStore(cfg.trajectories)
    trajectories = [t for t in store if (t.split, t.task_id, t.variation, 1) in rows]
    return cfg, rows, trajectories


def live_contexts(builder: ContextBuilder, task: str, steps: list[StepRecord]) -> dict[int, str]:
    """What an agent would build before each kept action, keyed by the example's step index."""
    contexts, kept = {}, 0
    for n, step in enumerate(steps):
        if builder.step_filter.keeps(step.action):
            if kept >= 1:
                contexts[kept] = builder(task, steps[:n], step.look, step.inventory)
            kept += 1
    return contexts


def test_every_example_is_rebuilt_from_its_raw_trajectory(tiny):
    cfg, rows, trajectories = tiny
    builder = ContextBuilder.from_data_config(cfg.data)
    rebuilt = {
        (t.split, t.task_id, t.variation, step): text
        for t in trajectories
        for step, text in live_contexts(builder, t.task_description, list(t.steps)).items()
    }
    assert rebuilt == rows


def test_a_live_episode_gives_the_dataset_inputs(tiny, session):
    """Replay a dev trajectory in the real simulator and build each context as an agent would."""
    cfg, rows, trajectories = tiny
    builder = ContextBuilder.from_data_config(cfg.data)
    trajectory = max((t for t in trajectories if t.split == "dev"), key=lambda t: len(t.steps))
    session.load(
        get_task(trajectory.task_id),
        trajectory.variation,
        simplifications=trajectory.simplifications,
        gold_path=True,
    )
    task = session.task_description()
    executed: list[StepRecord] = []
    compared = 0
    for action in (step.action for step in trajectory.steps):
        kept = builder.step_filter(executed)
        if builder.step_filter.keeps(action) and kept:
            context = builder(task, executed, session.look(), session.inventory())
            key = ("dev", trajectory.task_id, trajectory.variation, len(kept))
            assert context == rows[key]
            compared += 1
        executed.append(session.step(action, resolve_ambiguity=False))
    assert compared == sum(
        1 for key in rows if key[:3] == ("dev", trajectory.task_id, trajectory.variation)
    )
    assert compared >= 5


def test_a_context_needs_one_kept_step(compose_run):
    builder = ContextBuilder.from_data_config(compose_run().data)
    look_around = StepRecord("look around", "You see a room.", 0, 0, False, 1, "kitchen", "", "")
    with pytest.raises(ValueError, match="at least one executed step"):
        builder("Boil water.", [look_around], "This room is called the kitchen.", "")
