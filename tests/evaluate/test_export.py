"""``recipe=export``: chat-format data from the oracle store and a run, split by the simulator."""

import json

import pytest
from datasets import load_from_disk
from hydra.errors import ConfigCompositionException

from recipes.export import export
from swiftsage.data.chat import ChatFormat, item_actions
from swiftsage.errors import ConfigError
from swiftsage.evaluate.export import write_export
from swiftsage.evaluate.play.records import final_score
from swiftsage.tasks import get_task

FORMATS = [f.value for f in ChatFormat]


def _rows(path):
    return [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines()]


@pytest.fixture(scope="module")
def exported(compose_cfg, prepared_tiny, oracle_test_run, tmp_path_factory):
    """data=tiny's oracle trajectories (train, dev) and the oracle run's test episode."""
    out = tmp_path_factory.mktemp("export")
    cfg = compose_cfg("recipe=export", "data=tiny", f"paths.artifacts={prepared_tiny}",
                      f"export.runs=[{oracle_test_run.folder}]", f"export.out={out}",
                      "env.num_workers=1", "progress=false")  # fmt: skip
    return export(cfg, out / "hydra"), out


@pytest.mark.integration
def test_no_test_split_variation_reaches_a_train_export(exported, session):
    report, out = exported
    assert set(report.counts) == {"train", "dev", "test"} and report.counts["test"] == 1
    splits = {}
    for task_id in ("4-2", "7-1", "6-2"):
        session.load(get_task(task_id), 0)
        for split in ("train", "dev", "test"):
            splits.update({(task_id, v): split for v in session.split_variations(split)})
    for fmt in FORMATS:
        dataset = load_from_disk(str(out / fmt / "dataset"))
        assert set(dataset) == set(report.counts)
        for split in dataset:
            rows = _rows(out / fmt / f"{split}.jsonl")
            assert rows == dataset[split].to_list()
            assert {splits[r["task_id"], r["variation"]] for r in rows} == {split}
            assert all(r["split"] == split for r in rows)
    (test_item,) = _rows(out / "agenttraj" / "test.jsonl")
    assert test_item["source"].startswith("runs/oracle/") and test_item["score"] == 100
    losses = [t["loss"] for t in test_item["conversations"]]
    assert losses[:3] == [None, False, None] and set(losses[3::2]) == {True}


@pytest.mark.integration
def test_an_export_of_the_oracle_data_round_trips(exported, session):
    _, out = exported
    for split in ("train", "dev", "test"):
        items = {fmt: _rows(out / fmt / f"{split}.jsonl") for fmt in FORMATS}
        actions = [item_actions(item) for item in items["fastchat"]]
        for fmt in FORMATS[1:]:
            assert [item_actions(item) for item in items[fmt]] == actions
        for item, path in zip(items["fastchat"], actions, strict=True):
            session.load(get_task(item["task_id"]), item["variation"],
                         simplifications=item["simplifications"])  # fmt: skip
            # gold replays answer ambiguity questions themselves; runs answer 0 for the agent
            resolve = item["source"] != "oracle"
            scores = [session.step(a, resolve_ambiguity=resolve).score for a in path]
            assert final_score(scores) == item["score"], item["id"]


def test_bad_export_settings_get_clear_errors(compose_cfg, tmp_path):
    with pytest.raises(ConfigCompositionException) as err:
        compose_cfg("recipe=export", "export.formats=[fastchat,parquet]")
    assert "Invalid value 'parquet', expected one of [fastchat, agenttraj, openai]" in str(
        err.value.__cause__
    )
    with pytest.raises(ConfigError, match=r"export.splits: unknown \['holdout'\]"):
        write_export([], [ChatFormat.fastchat], ["holdout"], tmp_path)
    missing = tmp_path / "no-such-run"
    cfg = compose_cfg("recipe=export", "export.oracle=false", f"export.runs=[{missing}]")
    with pytest.raises(ConfigError, match=r"export.runs: .*no-such-run is not a run folder"):
        export(cfg, tmp_path / "hydra")
    cfg = compose_cfg("recipe=export", f"paths.artifacts={tmp_path}")
    with pytest.raises(ConfigError, match=r"no oracle trajectories at .* recipe=prepare"):
        export(cfg, tmp_path / "hydra")
