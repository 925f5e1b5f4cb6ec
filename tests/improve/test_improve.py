"""``recipe=improve``: the play split rule, the gold-path expert over real litellm, the
harvest's contexts (those Swift saw), the mixed dataset, the report, and (slow) the loop."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest
from datasets import load_from_disk
from lightning import Callback

from helpers.llm_server import Reply
from recipes.evaluate import evaluate
from recipes.improve import (
    PRETRAINED,
    improve,
    improve_settings,
    prepared_episodes,
    with_protocol,
)
from swiftsage.config.run import RunConfig
from swiftsage.data.trajectories import TrajectoryStore
from swiftsage.env import open_pool
from swiftsage.errors import ConfigError
from swiftsage.evaluate.play.records import EpisodeRecord, StepLog, run_records
from swiftsage.improve.config import HarvestConfig, MixConfig
from swiftsage.improve.expert import (
    GROUND_MARK,
    NEXT_ACTION,
    GoldPathExpert,
    expert_path,
    grounding_line,
    normalise,
    pour_objects,
    progress,
)
from swiftsage.improve.harvest import EmptyHarvest, harvest_round, replay_all, require_examples
from swiftsage.improve.mixing import mix_dataset, oracle_pairs
from swiftsage.improve.report import RoundRow, TaskRow, episode_costs, improve_markdown
from swiftsage.sage.actions import ActionTable
from swiftsage.sage.memory import SageState
from swiftsage.sage.parser import parse_actions
from swiftsage.swift.context import ContextBuilder
from swiftsage.swift.policy import SwiftPolicy
from swiftsage.swift.training import train_swift


def test_a_test_split_is_played_only_when_asked_for(compose_cfg):
    with pytest.raises(ConfigError, match=r"improve\.play\.allow_test=true"):
        improve_settings(compose_cfg("recipe=improve", "improve.play.split=test"))
    allowed = compose_cfg("recipe=improve", "improve.play.split=test",
                          "improve.play.allow_test=true")  # fmt: skip
    assert improve_settings(allowed).play.split == "test"
    with pytest.raises(ConfigError, match=r"improve\.rounds"):
        improve_settings(compose_cfg("recipe=improve", "improve.rounds=0"))


def expert_server(llm_server, trajectories: Path) -> GoldPathExpert:
    """The scripted server answering every request with the gold-path expert."""
    expert = GoldPathExpert(trajectories)
    llm_server.responder = lambda body: Reply(expert.answer(body["messages"]))
    return expert


def test_the_expert_grounds_the_gold_paths_next_actions_through_litellm(
    compose_run, prepared_tiny, llm_server, tmp_path
):
    expert_server(llm_server, prepared_tiny / "trajectories")
    run = compose_run(
        "data=tiny", "llm=vllm", "llm.model=openai/expert", f"llm.api_base={llm_server.base_url}",
        f"paths.artifacts={prepared_tiny}", f"llm.cache_dir={tmp_path}",
    )  # fmt: skip
    sage = run.parts().sage
    trajectory = next(t for t in TrajectoryStore(run.trajectories) if t.task_id == "4-2")
    path = expert_path(trajectory)
    cut = next(i for i, s in enumerate(trajectory.steps) if s.action.startswith("focus on"))
    state = SageState.before_step(trajectory, cut)
    plan = sage.plan(state)
    grounding = sage.ground(state, plan)
    done = path.index(trajectory.steps[cut].action)
    assert grounding.actions == path[done : done + 5]
    assert llm_server.count == 2  # plan and ground, no re-prompt
    assert f"variation {trajectory.variation}" in plan.text


def test_the_experts_progress_skips_moves_only():
    path = ["teleport to outside", "focus on baby elephant", "wait1"]
    assert progress(path, ["go to hallway", "go to outside", "wait1"]) == 1  # not past the focus
    assert progress(path, ["focus on baby elephant"]) == 2  # a skipped move is no missing step
    assert progress(path, ["teleport to outside", "focus on baby elephant", "wait1"]) == 3


def test_the_experts_progress_counts_the_pours_sage_wrote_with_into():
    """Sage's action table writes ``POUR(a, b)`` as ``pour a into b``; the gold path says
    ``pour a in b``. Both are one pour: the expert must not ask for it again."""
    red = "cup containing red paint in art studio"
    path = ["teleport to art studio", f"pour {red} in jug", "mix jug"]
    assert progress(path, ["teleport to art studio", f"pour {red} into jug"]) == 2
    assert normalise(f"pour {red} into jug") == f"pour {red} in jug"


def test_the_expert_writes_a_pour_between_qualified_objects_as_a_call(compose_run, tmp_path):
    """6-2's gold pours name cups by where they stand; read as plain text, ``pour {0} in {1}``
    splits at the last "in", so the expert writes ``POUR(a, b)`` at the split that names two
    objects (the simulator accepts that pour in dev variation 19, the plain reading's not)."""
    table = ActionTable(compose_run().prompt.action_types)

    def sage_reads(line: str) -> list[str]:
        return [a.action for a in parse_actions(f"Action 1: {line}", table).parsed]

    gold = "pour cup containing red paint in art studio in cup containing nothing in table"
    assert sage_reads(gold) == [
        "pour cup containing red paint in art studio in cup containing nothing into table"
    ]
    assert sage_reads(grounding_line(gold)) == [
        "pour cup containing red paint in art studio into cup containing nothing in table"
    ]
    # with two "in", a room stands in nothing: one split names two objects
    two = "pour cup containing blue paint in art studio in jug"
    assert pour_objects(two) == ("cup containing blue paint in art studio", "jug")
    assert sage_reads(grounding_line(two)) == sage_reads(two)
    assert grounding_line("pour red paint in bowl") == "pour red paint in bowl"
    assert grounding_line("focus on cup containing orange paint in table") == (
        "focus on cup containing orange paint in table"
    )
    # the grounding answer: one line per planned action
    prompt = f"plan\n{GROUND_MARK}\nnext: {gold}\nnext: focus on orange paint"
    answer = GoldPathExpert(tmp_path).answer([{"role": "user", "content": prompt}])
    assert answer.splitlines() == [f"Action 1: {grounding_line(gold)}",
                                   "Action 2: focus on orange paint"]  # fmt: skip


def test_the_expert_answers_from_the_room_and_start_the_episode_has(compose_run, prepared_tiny):
    """Sage's real plan prompts: a gold action taken in another room than the current one
    comes after a teleport there, and a variation is told apart by its start room."""
    run = compose_run("data=tiny", "llm=gold_expert", f"paths.artifacts={prepared_tiny}")
    sage = run.parts().sage
    expert = GoldPathExpert(run.trajectories)
    trajectories = list(TrajectoryStore(run.trajectories))
    trajectory, cut = next(
        (t, i)
        for t in trajectories
        for i, s in enumerate(t.steps)
        if s.action.startswith("focus on") and s.room != t.steps[0].room
    )
    gold = trajectory.steps[cut]

    def next_actions(state: SageState) -> list[str]:
        prompt = sage.plan_messages(state)[-1]["content"]
        return NEXT_ACTION.findall(expert.answer([{"role": "user", "content": prompt}]))

    state = SageState.before_step(trajectory, cut)
    assert next_actions(state)[0] == gold.action  # in the gold room: the gold action
    back_at_start = replace(state, look=trajectory.steps[0].look)
    assert next_actions(back_at_start)[:2] == [f"teleport to {gold.room}", gold.action]
    # before any action, the variation that starts where the episode does answers
    starts = {(t.task_id, t.variation): t.steps[0].room for t in trajectories}
    for t in trajectories:
        found = expert.lookup(t.task_description, [], start_room=t.steps[0].room)
        assert found is not None and starts[t.task_id, found.variation] == t.steps[0].room


def test_harvested_contexts_are_those_swift_saw(compose_cfg, tiny_stack, llm_server, tmp_path):
    """A SwiftSage episode with the expert as Sage: every harvested Swift step's context
    makes the same Swift propose exactly the candidates it recorded at that step."""
    cfg = compose_cfg(*tiny_stack, "recipe=improve", "agent=swiftsage", "llm=vllm",
                      "llm.model=openai/expert", f"llm.api_base={llm_server.base_url}",
                      f"llm.cache_dir={tmp_path / 'cache'}", f"paths.outputs={tmp_path}",
                      "eval.step_limit=12", "explorer.enabled=false")  # fmt: skip
    run = RunConfig.of(cfg)
    expert_server(llm_server, run.trajectories)
    episodes = prepared_episodes(run.dataset, "train", 1)
    play_cfg = with_protocol(cfg, "improve_play", "train", {"4-2": episodes["4-2"]}, None)
    played = evaluate(play_cfg, tmp_path / "play")
    [record] = run_records(played.folder)
    assert record.status == "finished"
    typed = RunConfig.of(play_cfg)
    with open_pool(typed.env) as pool:
        replays = replay_all(pool, [record], typed.eval.settings_for(typed.env, typed.agent))
    contexts = ContextBuilder.from_data_config(run.data)
    oracle = oracle_pairs(run.dataset)
    every_step = HarvestConfig(sage_rewarded=True, min_episode_score=0, drop_fatal=True)
    harvest = harvest_round(1, [record], replays, contexts, every_step, set(oracle), oracle, "p")
    assert replays[("4-2", record.variation)].diverged_at is None
    assert harvest.examples and harvest.counts.new == len(harvest.examples)
    policy = SwiftPolicy.from_artifact(run.swift, num_beams=5, num_return_sequences=5,
                                       max_new_tokens=16)  # fmt: skip
    swift_steps = [e for e in harvest.examples if e["module"] == "swift"]
    assert swift_steps
    for example in swift_steps:
        step = record.steps[example["step"]]
        assert policy.propose([example["input"]], len(step.candidates))[0] == list(step.candidates)
        assert example["target"] == step.executed and example["round"] == 1
        assert example["episode"] == f"p/4-2/{record.variation}"
    # the same episode harvested again gives nothing new: duplicates are counted, not kept
    seen = set(oracle) | {(e["input"], e["target"]) for e in harvest.examples}
    again = harvest_round(2, [record], replays, contexts, every_step, seen, oracle, "p")
    assert not again.examples and again.counts.duplicates_earlier == len(harvest.examples)
    with pytest.raises(EmptyHarvest, match="round 2's harvest found no new Swift example"):
        require_examples(again, every_step)


def test_the_mixed_dataset_weights_sources_and_keeps_provenance(prepared_tiny, compose_run):
    run = compose_run("data=tiny", f"paths.artifacts={prepared_tiny}")
    oracle = load_from_disk(str(run.dataset / "dataset"))
    harvested = [
        {"input": f"context {i}", "target": "focus on cupboard", "task_id": "4-2", "variation": 3,
         "step": i, "module": "sage", "round": 1, "episode": "swiftsage/abc/4-2/3"}
        for i in range(4)
    ]  # fmt: skip
    mixed = mix_dataset(prepared_tiny, run.dataset, harvested, MixConfig(1.0, 2.5, 0))
    train = load_from_disk(str(mixed.path / "dataset"))["train"]
    assert mixed.oracle == len(oracle["train"]) and mixed.harvested == 10  # 2 x 4 + half of 4
    assert len(train) == mixed.oracle + mixed.harvested
    assert sorted(set(train["module"])) == ["oracle", "sage"]
    assert train["input"].count("context 0") + train["input"].count("context 1") >= 4
    dev = load_from_disk(str(mixed.path / "dataset"))["dev"]
    assert dev["input"] == oracle["dev"]["input"]  # every round selects on the oracle's dev
    lines = (mixed.path / "harvest.jsonl").read_text().splitlines()
    assert [json.loads(line) for line in lines] == harvested
    assert mix_dataset(prepared_tiny, run.dataset, harvested, MixConfig(1.0, 2.5, 0)) == mixed


class TrainingModes(Callback):
    """Whether the network was in training mode at each training batch."""

    def __init__(self) -> None:
        self.training: list[bool] = []

    def on_train_batch_start(self, trainer, pl_module, batch, batch_idx) -> None:
        self.training.append(pl_module.model.training)


def test_a_round_fine_tunes_the_checkpoint_in_training_mode(compose_run, tiny_stack, tmp_path):
    """A round's Swift is loaded with from_pretrained (eval mode); its fine-tune must still
    train with dropout on."""
    run = compose_run(*tiny_stack, "logger=none")
    model = replace(run.model, backbone={"_target_": PRETRAINED, "name_or_path": str(run.swift)})
    modes = TrainingModes()
    train_swift(model, run.data, run.dataset, tmp_path / "swift", tmp_path / "train",
                trainer={**run.trainer, "max_steps": 1}, logger=run.logger, config={},
                callbacks=[modes])  # fmt: skip
    assert modes.training and all(modes.training)


@pytest.mark.slow
def test_the_loop_runs_a_round_and_reuses_it(compose_cfg, tiny_stack, tmp_path):
    """recipe=improve with the gold-path expert: round 1 fine-tunes from round 0's Swift,
    its dev run is an ordinary run, and a rerun reuses every stage."""
    cfg = compose_cfg(*tiny_stack, "recipe=improve", "llm=gold_expert", "logger=csv",
                      "improve.rounds=1", "improve.max_steps=4", "eval.step_limit=20",
                      "improve.play.variations_per_task=2", f"paths.outputs={tmp_path}",
                      "explorer.enabled=false")  # fmt: skip
    rows = improve(cfg, tmp_path / "out")
    assert [r.round for r in rows] == [0, 1] and rows[1].harvested > 0 and rows[1].used > 0
    text = (tmp_path / "out" / "improve.md").read_text()
    assert "| 1 |" in text and (tmp_path / "out" / "improve.png").stat().st_size > 0
    for row in rows:  # the per-task rows add up to the round's own figures
        assert sum(t.episodes for t in row.tasks) == row.episodes
        calls = sum(t.llm_calls * t.episodes for t in row.tasks) / row.episodes
        assert calls == pytest.approx(row.llm_calls)
    assert {t.task for t in rows[0].tasks} == {"4-2", "7-1", "6-2"}
    assert "| Round | " + " | ".join(t.task for t in rows[0].tasks) + " |" in text
    assert "paired" in (tmp_path / "out" / "round_1" / "report.md").read_text().lower()
    config = (Path(rows[1].run) / "config.yaml").read_text()
    assert "_improve1" in config and "Pretrained" in config
    assert improve(cfg, tmp_path / "again") == rows


def test_sages_share_for_need_leaves_out_the_critical_hand_overs():
    """Each Sage action belongs to the call before it: a buffer the critical rule asked for
    counts in Sage's share, not in its share for need."""

    def step(module: str, reason: str | None = None) -> StepLog:
        info = {"sage_call": True, "switch_reason": reason} if reason else {}
        return StepLog("a", "a", "obs", 0, 0, module, info=info)

    steps = (step("swift"), step("sage", "critical"), step("sage"), step("swift"),
             step("sage", "stuck"), step("sage"))  # fmt: skip
    record = EpisodeRecord("4-2", 0, "swiftsage", "h", "finished", 100, steps)
    costs = episode_costs([record, replace(record, steps=steps[:3])])
    assert costs["sage_share"] == pytest.approx(100 * 6 / 9)
    assert costs["sage_need_share"] == pytest.approx(100 * 2 / 9)
    assert (costs["sage_calls"], costs["critical_calls"]) == (1.5, 1.0)
    assert costs["swift_critical"] == 0


def test_the_critical_actions_swift_took_on_its_confidence_are_counted():
    confident = StepLog("focus on bowl", "focus on bowl", "obs", 100, 100, "swift",
                        info={"confident_critical": True})  # fmt: skip
    plain = StepLog("look around", "look around", "obs", 0, 0, "swift")
    records = [EpisodeRecord("4-2", v, "swiftsage", "h", "finished", 100, steps)
               for v, steps in ((0, (plain, confident)), (1, (plain,)))]  # fmt: skip
    assert episode_costs(records)["swift_critical"] == 0.5


def test_the_report_writes_intervals_and_unpriced_costs():
    rows = [
        RoundRow(0, "runs/a", 6, 40.0, 20.0, 60.0, 33.3, 0.0, 66.7, 70.0, 30.0, 20.0, 2.0, 1.0,
                 0.0, 4.0, 3000.0, 120.0, None, 0, 0),
        RoundRow(1, "runs/b", 6, 45.0, 25.0, 65.0, 50.0, 16.7, 83.3, 90.0, 10.0, 2.5, 0.5, 0.5,
                 0.5, 1.0, 800.0, 30.0, 0.0123, 12, 24),
    ]  # fmt: skip
    rows[0] = replace(rows[0], tasks=(TaskRow("4-2", 3, 50.0, 4.0, 25.0, 2.0),
                                      TaskRow("6-2", 3, 30.0, 12.5, 40.0, 6.0)))  # fmt: skip
    rows[1] = replace(rows[1], tasks=(TaskRow("6-2", 3, 45.0, 6.0, 10.0, 1.0),))
    text = improve_markdown(rows, ["a note"])
    assert "| Round | 4-2 | 6-2 |" in text
    assert "| 0 | 50.0 · 4.0 · 25.0 · 2.00 | 30.0 · 12.5 · 40.0 · 6.00 |" in text
    assert "| 1 | — | 45.0 · 6.0 · 10.0 · 1.00 |" in text
    row = "| 0 | 6 | 40.0 [20.0, 60.0] | 33.3 [0.0, 66.7] | 70.0 | 30.0 | 20.0 | 2.00 | 1.00 |"
    assert row + " 0.00 | 4.00 |" in text and "| 0.50 | 0.50 | 1.00 |" in text
    assert "| — | 0 | 0 |" in text and "| 0.0123 | 12 | 24 |" in text
    assert "- round 1: `runs/b`" in text and text.rstrip().endswith("a note")
