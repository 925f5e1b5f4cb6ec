"""Metrics, intervals, scoring options, protocols, run labels and provenance."""

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hydra.errors import ConfigCompositionException
from omegaconf import OmegaConf

from helpers.paths import FIXTURES
from swiftsage.config.identity import run_identity
from swiftsage.config.run import RunConfig
from swiftsage.errors import ConfigError
from swiftsage.evaluate.play.evaluation import select_episodes
from swiftsage.evaluate.play.records import EpisodeLog, EpisodeRecord, StepLog, final_score
from swiftsage.evaluate.reproduce.provenance import (
    PROVENANCE_FILE,
    current_versions,
    record_provenance,
)
from swiftsage.evaluate.results.metrics import Bootstrap, BootstrapSettings, episode_metrics
from swiftsage.evaluate.results.report import (
    Run,
    distinguishing_labels,
    paired_comparison,
    render_report,
)
from swiftsage.evaluate.results.sweep import RUN_POINTER, write_summary
from swiftsage.evaluate.results.tables import Scoring, results_csv, results_markdown, summarize
from swiftsage.tasks import TASKS

ETO = FIXTURES / "eto_sciworld.json"


def _record(task, variation, scores, agent="x"):
    steps = tuple(StepLog("a", "a", "o", s, 0, "swift") for s in scores)
    return EpisodeRecord(task, variation, agent, "h", "finished", final_score(scores), steps)


# 4-2: a success in 2 steps, and an episode that ends at −100 after reaching 25;
# 1-1: a task that scores 0
RECORDS = [
    _record("4-2", 0, [50, 100]),
    _record("4-2", 1, [25, 25, 25, -100]),
    _record("1-1", 0, [0, 0]),
    _record("1-1", 1, [0]),
]


def test_episode_metrics_by_hand():
    success, fatal = (episode_metrics(r) for r in RECORDS[:2])
    assert (success.lenient, success.strict, success.success) == (100, 100, 1.0)
    assert (success.max_score, success.fatal, success.steps_to_success) == (100, 0.0, 2)
    assert (fatal.lenient, fatal.strict, fatal.success) == (25, 0, 0.0)
    assert (fatal.max_score, fatal.fatal, fatal.steps_to_success) == (25, 1.0, None)


def test_task_and_group_metrics_by_hand():
    results = summarize(RECORDS, "x", None)
    long_, short = results.tasks
    assert short.name == "4-2" and short.score == 62.5 and short.other_score == 50  # strict
    assert (short.success, short.max_score, short.fatal, short.steps_to_success) == (
        50, 62.5, 50, 2
    )  # fmt: skip
    assert long_.name == "1-1" and (long_.score, long_.success, long_.max_score) == (0, 0, 0)
    assert long_.steps_to_success is None and long_.score_low == long_.score_high == 0
    overall = results.groups[-1]
    assert overall.name == "Overall" and overall.score == pytest.approx(31.25)
    other = results.other_overall  # the released reporting leaves out the zero-score task
    assert other.name == "Overall (tasks > 0)" and other.score == 62.5
    table = results_markdown(results, step_limit=300, paper_row=None, card="CARD", notes=["N"])
    assert table.startswith("CARD\n") and table.rstrip().endswith("N")
    assert "| **Overall (tasks > 0)** |  | 2 | 62.50 |" in table
    assert "| 4-2 | S | 2 | 62.50 |" in table and "| 50.00 | 50.0 |" in table
    header, *_ = results_csv(results).splitlines()
    assert header.endswith("max_score,fatal,steps_to_success")


def test_strict_scoring_and_the_positive_overall():
    results = summarize(RECORDS, "x", None, scoring=Scoring("strict", "positive"))
    short = results.tasks[1]
    assert short.score == 50 and short.other_score == 62.5  # lenient is now the other one
    assert results.groups[-1].name == "Overall (tasks > 0)" and results.groups[-1].score == 50
    assert results.other_overall.name == "Overall" and results.other_overall.score == 25
    no_zero = summarize(RECORDS[:2], "x", None)
    assert no_zero.other_overall is None  # the two means agree: one row


def test_the_bootstrap_is_seeded_and_its_interval_holds_the_mean():
    values = {"4-2": [0, 100, 100, 25, 50, 100, 0, 75], "1-1": [10, 20, 30]}
    settings = BootstrapSettings(samples=500, seed=7)
    first, again = (Bootstrap(settings).task_replicates(values) for _ in range(2))
    assert all(np.array_equal(first[t], again[t]) for t in values)
    engine = Bootstrap(settings)
    for task, task_values in values.items():
        low, high = engine.interval(first[task])
        assert low <= np.mean(task_values) <= high and low < high
    low, high = engine.mean_of_means(first, ["4-2", "1-1"])
    assert low <= (np.mean(values["4-2"]) + 20) / 2 <= high
    other = Bootstrap(BootstrapSettings(samples=500, seed=8)).task_replicates(values)
    assert not np.array_equal(first["4-2"], other["4-2"])
    with pytest.raises(ValueError, match="confidence"):
        Bootstrap(BootstrapSettings(confidence=1.5))


def test_scoring_options_compose_and_unknown_ones_list_the_valid(compose_cfg):
    cfg = compose_cfg("eval.scoring.episode=strict", "eval.scoring.overall=positive")
    assert (cfg.eval.scoring.episode, cfg.eval.scoring.overall) == ("strict", "positive")
    with pytest.raises(ConfigCompositionException) as err:
        compose_cfg("eval.scoring.episode=harsh")
    assert "lenient" in str(err.value.__cause__) and "strict" in str(err.value.__cause__)


def test_presentation_settings_leave_the_run_folder_unchanged(compose_cfg):
    base = run_identity(RunConfig.of(compose_cfg("agent=oracle")))
    shown = run_identity(RunConfig.of(compose_cfg("agent=oracle", "eval.scoring.overall=positive",
                                     "eval.metrics.seed=3", "eval.notes=x")))  # fmt: skip
    assert shown == base and "episodes" not in base["eval"] and "step_limits" not in base["eval"]
    assert run_identity(RunConfig.of(compose_cfg("agent=oracle", "eval=eto_test")))["eval"][
        "step_limits"
    ]


def _eto_pairs(split):
    by_name = {t.sw_name: t.task_id for t in TASKS}
    data = json.loads(ETO.read_text())
    pairs = sorted((by_name[name], variation) for name, variation in data[split])
    limits = {by_name[name]: limit for name, limit in data["max_steps"].items()}
    return pairs, limits


def test_the_eto_protocols_list_exactly_etos_episodes_and_step_limits(compose_cfg, settings_of):
    for split, count in (("test", 211), ("dev", 194)):
        cfg = compose_cfg(f"eval=eto_{split}")
        pairs, limits = _eto_pairs(split)
        listed = sorted((t, v) for t, vs in cfg.eval.episodes.items() for v in vs)
        assert listed == pairs and len(listed) == count
        assert len({t for t, _ in listed}) == 24
        settings = settings_of(f"eval=eto_{split}")
        assert {t: settings.limit_for(t) for t in limits} == limits
    assert compose_cfg("eval=test_all").eval.variations_per_task is None
    own = settings_of("++eval.step_limits={4-2: 15}", "eval.limit_moves=false")
    assert (own.limit_for("4-2"), own.limit_for("1-1"), own.limit_moves) == (15, 300, False)
    with pytest.raises(ConfigError, match="9-9"):
        settings_of("++eval.step_limits={9-9: 15}")


def test_the_eto_test_protocol_selects_its_211_test_episodes(compose_run, env_config):
    chosen = select_episodes(compose_run("eval=eto_test").eval, env_config)  # no JVM
    assert sorted(chosen) == _eto_pairs("test")[0]
    outside = compose_run("eval=eto_test", "eval.episodes={4-2: [0]}").eval
    with pytest.raises(ConfigError, match="not in the test split"):
        select_episodes(outside, env_config)


def test_per_task_step_limits_fall_back_to_the_protocol_limit(settings_of):
    settings = replace(settings_of("eval.step_limit=300"), step_limits={"4-2": 15})
    assert settings.limit_for("4-2") == 15 and settings.limit_for("1-1") == 300
    assert settings.move_limit_for("4-2") == 15  # the simulator's moves count too
    actions_only = replace(settings, limit_moves=False)
    assert actions_only.limit_for("4-2") == 15 and actions_only.move_limit_for("4-2") > 10**9


def test_runs_are_labelled_by_the_settings_that_differ():
    def config(k, llm, model="gpt-4"):
        return {"agent": {"name": "swiftsage"}, "data": {"k": k}, "paths": {"outputs": k},
                "llm": {"name": llm, "model": model}}  # fmt: skip

    labels = distinguishing_labels(
        [config(1, "gpt4"), config(5, "gpt4"), config(5, "gpt4o", "gpt-4o")], ["a", "b", "c"]
    )
    assert labels == ["data.k=1, llm=gpt4", "data.k=5, llm=gpt4", "data.k=5, llm=gpt4o"]
    # an option that differs stands for the options nested in it (agent.rules, …)
    nested = [
        {"agent": {"name": "oracle", "rules": None}},
        {"agent": {"name": "saycan", "rules": {"name": "saycan_original", "n": 5}}},
    ]
    assert distinguishing_labels(nested, ["a", "b"]) == ["agent=oracle", "agent=saycan"]
    same = distinguishing_labels([config(1, "a"), config(1, "a")], ["swiftsage@1a", "swiftsage@2b"])
    assert same == ["swiftsage@1a", "swiftsage@2b"]  # nothing differs: agent@folder


def test_paired_comparison_by_hand():
    base = [_record("4-2", 0, [50]), _record("4-2", 1, [100]), _record("1-1", 0, [10])]
    other = [_record("4-2", 0, [70]), _record("4-2", 1, [100]), _record("1-1", 0, [10]),
             _record("1-1", 5, [90])]  # fmt: skip

    def run(records):
        return Run(Path("."), "r", {}, records, summarize(records, "x", None))

    rows = paired_comparison(run(base), run(other), BootstrapSettings(samples=200))
    assert rows[0] == "| 1-1 | 1 | +0.00 | [+0.0, +0.0] | ≈ within noise |"  # 1-1/5 unpaired
    assert rows[1].startswith("| 4-2 | 2 | +10.00 | [+0.0, +20.0] | ≈ within noise |")
    assert rows[2].startswith("| **Overall** | 3 | +5.00 |")


@pytest.mark.integration
def test_a_run_folder_never_mixes_simulator_versions(tmp_path):
    versions = record_provenance(tmp_path, has_records=False)
    assert versions == current_versions() and versions["java"] != "unknown"
    saved = json.loads((tmp_path / PROVENANCE_FILE).read_text())
    saved["versions"]["scienceworld"] = "0.9"
    (tmp_path / PROVENANCE_FILE).write_text(json.dumps(saved))
    with pytest.raises(ConfigError, match="never mixes simulator versions"):
        record_provenance(tmp_path, has_records=True)
    saved["versions"]["scienceworld"], saved["versions"]["python"] = versions["scienceworld"], "2.7"
    (tmp_path / PROVENANCE_FILE).write_text(json.dumps(saved))
    record_provenance(tmp_path, has_records=True)  # another Python is only recorded
    assert json.loads((tmp_path / PROVENANCE_FILE).read_text())["history"][-1]["python"] == "2.7"


def _run_folder(root, k, scores_by_episode):
    folder = root / "runs" / "swift_only" / f"hash{k}"
    folder.mkdir(parents=True)
    config = {"agent": {"name": "swift_only", "paper_row": None}, "data": {"k": k},
              "eval": {"name": "test10"}, "paths": {"outputs": str(root)}}  # fmt: skip
    (folder / "config.yaml").write_text(OmegaConf.to_yaml(OmegaConf.create(config)))
    log = EpisodeLog(folder / "episodes.jsonl")
    for (task, variation), scores in scores_by_episode.items():
        log.append(_record(task, variation, scores, "swift_only"))
    return folder


def test_a_sweep_summary_and_a_report_name_the_swept_values(tmp_path):
    episodes = {1: {("4-2", 0): [50], ("4-2", 1): [20]}, 5: {("4-2", 0): [80], ("4-2", 1): [60]}}
    sweep = tmp_path / "multirun"
    for k, scores in episodes.items():
        job = sweep / f"data.k={k}"
        (job / ".hydra").mkdir(parents=True)
        (job / ".hydra" / "overrides.yaml").write_text(f"- data.k={k}\n- agent=swift_only\n")
        folder = _run_folder(tmp_path, k, scores)
        (job / RUN_POINTER).write_text(json.dumps({"run": str(folder)}))
    points = write_summary(sweep)
    assert [p.values for p in points] == [{"data.k": "1"}, {"data.k": "5"}]
    assert [p.overall.score for p in points] == [35, 70]
    table = (sweep / "sweep.md").read_text()
    assert "| data.k | run |" in table and "| 5 | data.k=5 | 2 | 70.0 [60.0, 80.0] |" in table
    assert (sweep / "sweep.png").stat().st_size > 5_000
    report = render_report(tmp_path / "runs")
    assert "| Task | data.k=1 | data.k=5 |" in report
    assert "### data.k=5 − data.k=1, paired by episode" in report
    assert "| **Overall** | 2 | +35.00 |" in report
