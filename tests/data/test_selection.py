"""Down-sampling: variation caps (against the paper's Table 2) and dropped steps."""

import json

import pytest

from helpers.shipped import shipped
from swiftsage.data.build import trajectory_examples
from swiftsage.data.collect import Collector
from swiftsage.data.formats import V4Formatter
from swiftsage.data.selection import (
    StepFilter,
    VariationOrder,
    check_splits,
    select_variations,
)
from swiftsage.data.trajectories import Trajectory
from swiftsage.env.pool import EnvPool
from swiftsage.env.records import StepRecord
from swiftsage.errors import ConfigError
from swiftsage.tasks import TASKS, get_task

PAPER_SPLITS = {"train": None, "dev": 10}
PAPER_FILTER = StepFilter(("look around",), ("close door",))  # data=paper's downsample


def test_default_caps_reproduce_table_2_exactly(session):
    caps = shipped().data.downsample.variation_caps  # data=paper
    for task in TASKS:
        session.load(task, 0)
        splits = {s: session.split_variations(s) for s in ("train", "dev", "test")}
        selected = select_variations(task, splits, PAPER_SPLITS, caps, seed=1)
        assert (len(selected["train"]), len(selected["dev"])) == (
            task.paper_train,
            task.paper_dev,
        ), task.task_id


def test_caps_are_drawn_over_all_variations_and_seeded():
    task = get_task("3-3")
    splits = {
        "train": list(range(450)),
        "dev": list(range(450, 675)),
        "test": list(range(675, 900)),
    }
    first = select_variations(task, splits, {"train": None, "test": None}, {"3-3": 100}, seed=1)
    again = select_variations(task, splits, {"train": None, "test": None}, {"3-3": 100}, seed=1)
    other = select_variations(task, splits, {"train": None, "test": None}, {"3-3": 100}, seed=2)
    assert first == again and first != other
    assert 30 < len(first["train"]) < 70  # about half of the 100 kept land in train
    assert all(v < 450 for v in first["train"]) and first["train"] == sorted(first["train"])


def test_per_split_limits_take_the_first_variations():
    task = get_task("4-2")
    splits = {"train": [0, 1, 2, 3], "dev": [4, 5, 6], "test": [7]}
    assert select_variations(task, splits, {"train": 2, "dev": None}, {}, 1) == {
        "train": [0, 1],
        "dev": [4, 5, 6],
    }


def test_spread_limits_take_variations_across_the_split():
    """6-2's train variations 0–11 ask for green paint and 12–17 for orange: the first 4
    are all green, 4 spread ones are not."""
    task = get_task("6-2")
    splits = {"train": list(range(18)), "dev": list(range(18, 27)), "test": []}
    limits = {"train": 4, "dev": 20}
    spread = select_variations(task, splits, limits, {}, 1, VariationOrder.spread)
    assert spread == {"train": [0, 4, 9, 13], "dev": list(range(18, 27))}
    assert select_variations(task, splits, limits, {}, 1)["train"] == [0, 1, 2, 3]
    six = select_variations(task, splits, {"train": 6}, {}, 1, VariationOrder.spread)
    assert six["train"] == [0, 3, 6, 9, 12, 15]


def test_the_collector_plans_with_the_order_it_is_given(tmp_path):
    """The plan reads the split ids from ``catalog.json`` (no simulator) and spreads them."""
    catalog = {"6-2": {"train": list(range(18)), "dev": list(range(18, 27)), "test": []}}
    (tmp_path / "catalog.json").write_text(json.dumps(catalog))
    collector = Collector(tmp_path, _no_simulator, progress=False)
    tasks, limits = [get_task("6-2")], {"train": 4}
    first = collector.plan(tasks, limits, {}, 1, VariationOrder.first)
    assert first["6-2"]["train"] == [0, 1, 2, 3]
    spread = collector.plan(tasks, limits, {}, 1, VariationOrder.spread)
    assert spread["6-2"]["train"] == [0, 4, 9, 13]


def _no_simulator() -> EnvPool:
    raise AssertionError("the plan must not start a simulator when the catalog is on disk")


@pytest.mark.parametrize(
    ("splits", "message"), [({"valid": 3}, "unknown split"), ({"dev": 0}, "must be >= 1")]
)
def test_bad_splits_are_refused(splits, message):
    with pytest.raises(ConfigError, match=message):
        check_splits(splits)


def _step(action: str) -> StepRecord:
    return StepRecord(action, "ok", 0, 0, False, 0, "hallway", "look", "inv")


def _trajectory(actions: list[str]) -> Trajectory:
    steps = tuple(_step(a) for a in actions)
    return Trajectory("4-2", 0, "train", "", "Find it.", steps, 100, "success", 1)


def test_step_filter_drops_look_around_and_close_door():
    keep = PAPER_FILTER
    actions = [
        "open door to kitchen",
        "look around",
        "close door to hallway",
        "focus on cup",
        "look at cup",
    ]
    assert [s.action for s in keep([_step(a) for a in actions])] == [
        "open door to kitchen",
        "focus on cup",
        "look at cup",
    ]


def test_trajectories_left_too_short_give_no_examples():
    formatter, keep = V4Formatter(), PAPER_FILTER
    assert (
        trajectory_examples(_trajectory(["look around", "focus on cup"]), formatter, keep, 2) == []
    )
    examples = trajectory_examples(
        _trajectory(["go to kitchen", "look around", "focus on cup", "move cup to box"]),
        formatter,
        keep,
        2,
    )
    assert [(e["step"], e["target"]) for e in examples] == [
        (1, "focus on cup"),
        (2, "move cup to box"),
    ]
