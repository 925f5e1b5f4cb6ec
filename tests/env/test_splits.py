"""Each task's splits: the table measured on the pinned simulator, and the fallback for
any other release."""

import pytest

from swiftsage.env import describe_task, task_splits
from swiftsage.env import splits as splits_module
from swiftsage.env.splits import MEASURED_VERSION, measured_splits
from swiftsage.tasks import TASK_IDS


@pytest.mark.integration
def test_the_table_is_what_the_simulator_says_for_every_task(session):
    assert splits_module.version("scienceworld") == MEASURED_VERSION  # the pinned release
    for task_id in TASK_IDS:
        assert measured_splits(task_id) == describe_task(session, task_id), task_id


def test_the_pinned_simulator_needs_no_jvm_for_its_splits():
    def no_pool():
        raise AssertionError("the table covers the pinned simulator")

    found = task_splits(["4-2", "8-2"], no_pool)
    assert [len(found["4-2"][s]) for s in ("train", "dev", "test")] == [150, 75, 75]
    assert found["8-2"] == {"train": [0, 1, 2, 3], "dev": [4, 5], "test": [6, 7, 8, 9]}


def test_another_release_reads_its_splits_from_the_simulator(monkeypatch):
    monkeypatch.setattr(splits_module, "version", lambda package: "1.3.0")
    assert measured_splits("4-2") is None

    def pool():
        raise LookupError("the simulator was asked")

    with pytest.raises(LookupError, match="the simulator was asked"):
        task_splits(["4-2"], pool)
