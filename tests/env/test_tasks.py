import pytest

from swiftsage.tasks import TASK_IDS, TASKS, UnknownTaskError, get_task, resolve_tasks


def test_catalog_has_the_30_paper_tasks_in_order():
    assert len(TASKS) == 30
    assert TASK_IDS[0] == "1-1" and TASK_IDS[-1] == "10-2"
    assert len(set(TASK_IDS)) == 30
    assert len({t.sw_name for t in TASKS}) == 30


def test_catalog_matches_the_papers_table_2_totals():
    assert sum(t.paper_train for t in TASKS) == 2157
    assert sum(t.paper_dev for t in TASKS) == 259
    assert sum(t.paper_test for t in TASKS) == 270
    assert sum(t.paper_examples for t in TASKS) == 62083
    counts = {c: sum(t.length_class == c for t in TASKS) for c in "SML"}
    assert counts == {"S": 10, "M": 8, "L": 12}


def test_every_name_is_known_to_the_simulator(session):
    simulator_names = set(map(str, session._call("getTaskNames")))
    assert {t.sw_name for t in TASKS} == simulator_names


def test_lookup_by_id_and_by_name():
    assert get_task("4-2").sw_name == "find-non-living-thing"
    assert get_task("boil").task_id == "1-1"
    assert get_task("2-2").title == "Measuring Melting Point (known)"
    assert [t.task_id for t in resolve_tasks(["7-1", "1-1", "boil"])] == ["1-1", "7-1"]
    assert len(resolve_tasks("all")) == 30


def test_unknown_id_lists_the_valid_ones():
    with pytest.raises(UnknownTaskError, match=r"unknown task '11-1'.*1-1, 1-2.*10-2"):
        get_task("11-1")
