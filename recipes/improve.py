"""``python run.py recipe=improve``: rounds of play → harvest → fine-tune → evaluate.

Round 0 is the trained Swift inside the agent. Round ``r`` plays the agent with round
``r-1``'s Swift on the training variations, harvests Swift examples from those episodes,
fine-tunes round ``r-1``'s Swift on the oracle data mixed with every harvest so far, and
evaluates the new Swift inside the same agent on the dev variations. Each stage reuses
what its inputs hash to (run folders, harvests, datasets, checkpoints), so a finished
round costs nothing and a killed run resumes at the stage it was in.
"""

from __future__ import annotations

import copy
import json
import logging
from dataclasses import asdict, replace
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from recipes.evaluate import evaluate
from recipes.prepare import prepare_run
from recipes.train import train_run
from swiftsage.config.paths import swift_dir
from swiftsage.config.run import RunConfig
from swiftsage.env import open_pool
from swiftsage.errors import ConfigError, SwiftsageError
from swiftsage.evaluate.play.evaluation import EvalRun
from swiftsage.evaluate.play.records import finished_by_key, run_records
from swiftsage.evaluate.results.report import render_report
from swiftsage.evaluate.results.sweep import RUN_POINTER
from swiftsage.hashing import config_hash
from swiftsage.improve.config import ImproveConfig
from swiftsage.improve.harvest import (
    EmptyHarvest,
    Harvest,
    HarvestCounts,
    harvest_round,
    replay_all,
    require_examples,
)
from swiftsage.improve.mixing import MixedData, mix_dataset, oracle_pairs
from swiftsage.improve.report import RoundRow, improve_markdown, log_rounds, plot_rounds, round_row
from swiftsage.swift.config import TrainedFor
from swiftsage.swift.context import ContextBuilder
from swiftsage.swift.training import train_swift

log = logging.getLogger(__name__)
PRETRAINED = "swiftsage.swift.backbone.Pretrained"


class EvaluationFailed(SwiftsageError):
    """A round's dev run has no finished episode to measure."""


def improve_settings(cfg: DictConfig) -> ImproveConfig:
    """The typed ``improve`` node, its play split checked."""
    settings: ImproveConfig = OmegaConf.to_object(cfg.improve)  # type: ignore[assignment]
    play = settings.play
    if play.split not in ("train", "dev", "test"):
        raise ConfigError(f"improve.play.split={play.split!r}; choose from train, dev, test")
    if play.split == "test" and not play.allow_test:
        raise ConfigError(
            "improve.play.split=test would train Swift on the test split it is evaluated on; "
            "play the train variations (improve.play.split=train), or say so explicitly "
            "with improve.play.allow_test=true"
        )
    if settings.rounds < 1:
        raise ConfigError(f"improve.rounds must be >= 1, got {settings.rounds}")
    return settings


def with_protocol(cfg: DictConfig, name: str, split: str, episodes: dict[str, list[int]] | None,
                  per_task: int | None) -> DictConfig:  # fmt: skip
    """``cfg`` with its ``eval`` node playing ``episodes`` (or ``per_task`` of ``split``)."""
    out = copy.deepcopy(cfg)
    out.eval.name = name
    out.eval.split = split
    out.eval.tasks = list(cfg.data.tasks)
    out.eval.episodes = episodes or {}
    out.eval.variations_per_task = None if episodes else per_task
    return out


def prepared_episodes(dataset: Path, split: str, per_task: int | None) -> dict[str, list[int]]:
    """The first ``per_task`` variations of ``split`` that the prepared dataset selected."""
    selection = json.loads((dataset / "selection.json").read_text())
    return {task: list(by_split.get(split, []))[:per_task] for task, by_split in selection.items()
            if by_split.get(split)}  # fmt: skip


def with_swift(cfg: DictConfig, round_index: int, artifact: Path) -> DictConfig:
    """``cfg`` whose Swift is the checkpoint at ``artifact`` (round ``round_index``'s)."""
    if round_index == 0:
        return cfg
    out = copy.deepcopy(cfg)
    out.model.name = f"{cfg.model.name}_improve{round_index}"
    out.model.backbone = {"_target_": PRETRAINED, "name_or_path": str(artifact)}
    out.model.trainable = False
    out.model.trained_for = TrainedFor(format=str(cfg.data.format), k=int(cfg.data.k))
    return out


class Loop:
    """The rounds of one ``recipe=improve`` run (``cfg``'s agent, data, model and trainer)."""

    def __init__(self, cfg: DictConfig, output_dir: Path) -> None:
        self.cfg = cfg
        self.settings = improve_settings(cfg)
        self.run = RunConfig.of(cfg)
        if not (self.run.agent.uses_swift and self.run.model.trainable):
            raise ConfigError(
                f"recipe=improve fine-tunes Swift: agent={self.run.agent.name} with "
                f"model={self.run.model.name} has no Swift trained here (use agent=swiftsage "
                "and a trainable model= such as t5_tiny or flan_t5_large)"
            )
        self.output_dir = output_dir
        self.contexts = ContextBuilder.from_data_config(self.run.data)

    def folder(self, round_index: int) -> Path:
        return self.output_dir / f"round_{round_index}"

    def dev(self, round_index: int, artifact: Path) -> EvalRun:
        episodes = prepared_episodes(self.run.dataset, "dev", self.settings.dev_variations_per_task)
        cfg = with_protocol(self.cfg, "improve_dev", "dev", episodes, None)
        return evaluate(with_swift(cfg, round_index, artifact), self.folder(round_index) / "dev")

    def test(self, round_index: int, artifact: Path) -> None:
        cfg = copy.deepcopy(self.cfg)
        cfg.eval.tasks = list(self.cfg.data.tasks)
        evaluate(with_swift(cfg, round_index, artifact), self.folder(round_index) / "test")

    def play(self, round_index: int, artifact: Path) -> tuple[EvalRun, DictConfig]:
        play = self.settings.play
        episodes = None
        if play.split != "test":
            episodes = prepared_episodes(self.run.dataset, play.split, play.variations_per_task)
        cfg = with_protocol(self.cfg, "improve_play", play.split, episodes,
                            play.variations_per_task)  # fmt: skip
        cfg = with_swift(cfg, round_index - 1, artifact)
        return evaluate(cfg, self.folder(round_index) / "play"), cfg

    def harvest(self, round_index: int, played: EvalRun, play_cfg: DictConfig,
                seen: set[tuple[str, str]], oracle: set[tuple[str, str]]) -> Harvest:  # fmt: skip
        """The round's new examples, from its stored harvest when one exists."""
        key = {
            "play": played.folder.name, "round": round_index, "dataset": self.run.dataset.name,
            "rules": asdict(self.settings.harvest), "seen": config_hash(sorted(seen)),
        }  # fmt: skip
        path = self.run.artifacts / "improve" / "harvest" / f"{config_hash(key)}.json"
        if path.is_file() and not self.run.force:
            stored = json.loads(path.read_text())
            harvest = Harvest(round_index, stored["examples"], HarvestCounts(**stored["counts"]))
            seen.update((e["input"], e["target"]) for e in harvest.examples)
            return harvest
        typed = RunConfig.of(play_cfg)
        settings = typed.eval.settings_for(typed.env, typed.agent)
        records = list(finished_by_key(run_records(played.folder)).values())
        with open_pool(self.run.env) as pool:
            replays = replay_all(pool, records, settings)
        harvest = harvest_round(round_index, records, replays, self.contexts,
                                self.settings.harvest, seen, oracle,
                                f"{self.run.agent.name}/{played.folder.name}")  # fmt: skip
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp")
        tmp.write_text(json.dumps({"counts": asdict(harvest.counts), "examples": harvest.examples}))
        tmp.replace(path)
        return harvest

    def train(self, round_index: int, previous: Path, mixed: MixedData) -> Path:
        """Fine-tune ``previous`` on the round's mixed dataset (or reuse the result)."""
        run = self.run
        model = replace(run.model, backbone={"_target_": PRETRAINED, "name_or_path": str(previous)})
        trainer = dict(run.trainer)
        if self.settings.max_steps is not None:
            trainer["max_steps"] = self.settings.max_steps
        out = swift_dir(run.artifacts, model, trainer, mixed.path)
        resume = (out.with_name(out.name + ".work") / "checkpoints" / "last.ckpt").is_file()
        config = {**run.saved, "improve_round": {"round": round_index, "from": str(previous),
                                                 "dataset": str(mixed.path)}}  # fmt: skip
        result = train_swift(model, run.data, mixed.path, out, self.folder(round_index) / "train",
                             trainer=trainer, logger=run.logger, config=config, force=run.force,
                             resume=resume)  # fmt: skip
        assert result.path is not None  # fast_dev_run is not a fine-tune
        return result.path

    def row(self, round_index: int, dev: EvalRun, harvested: int, used: int) -> RoundRow:
        records = list(finished_by_key(run_records(dev.folder)).values())
        if not records:
            raise EvaluationFailed(
                f"round {round_index}'s dev run finished no episode ({dev.summary.errors} "
                f"failed; their errors are in {dev.folder}/episodes.jsonl); rerun the same "
                "command to retry them"
            )
        return round_row(round_index, dev.folder, dev.results, records, harvested, used,
                         self.settings.price_model)  # fmt: skip

    def compare(self, round_index: int, base: EvalRun, dev: EvalRun) -> None:
        """The round's ``recipe=report`` against round 0, paired by episode."""
        report = render_report([base.folder, dev.folder], None, self.run.eval.bootstrap())
        (self.folder(round_index) / "report.md").write_text(report)


def improve(cfg: DictConfig, output_dir: Path) -> list[RoundRow]:
    """Run the rounds; write ``improve.md`` and ``improve.png`` (also when a harvest stops it)."""
    loop = Loop(cfg, output_dir)
    run, settings = loop.run, loop.settings
    prepare_run(run)
    base = train_run(run, loop.folder(0) / "train")
    assert base.path is not None  # a trainable Swift is exported
    artifact = base.path
    base_dev = loop.dev(0, artifact)
    rows = [loop.row(0, base_dev, 0, 0)]
    oracle = oracle_pairs(run.dataset)
    seen = set(oracle)
    harvested: list[dict[str, Any]] = []
    try:
        for r in range(1, settings.rounds + 1):
            played, play_cfg = loop.play(r, artifact)
            harvest = loop.harvest(r, played, play_cfg, seen, oracle)
            print(f"\nround {r} harvest: {harvest.counts.new} new examples from "
                  f"{harvest.counts.describe()}")  # fmt: skip
            require_examples(harvest, settings.harvest)
            harvested += harvest.examples
            mixed = mix_dataset(run.artifacts, run.dataset, harvested, settings.mix)
            artifact = loop.train(r, artifact, mixed)
            dev = loop.dev(r, artifact)
            if settings.test:
                loop.test(r, artifact)
            loop.compare(r, base_dev, dev)
            rows.append(loop.row(r, dev, harvest.counts.new, mixed.harvested))
    except EmptyHarvest:
        _write_report(loop, rows)
        raise
    _write_report(loop, rows)
    return rows


def _write_report(loop: Loop, rows: list[RoundRow]) -> None:
    out = loop.output_dir
    out.mkdir(parents=True, exist_ok=True)
    notes = []
    if loop.run.llm.name == "gold_expert":
        notes.append("Sage's answers come from the gold-path expert (`llm=gold_expert`): the "
                     "expert of an imitation loop, not a model.")  # fmt: skip
    if loop.settings.price_model:
        notes.append(f"$/ep: recorded prices, else the tokens priced as "
                     f"`{loop.settings.price_model}`.")  # fmt: skip
    table = improve_markdown(rows, notes)
    (out / "improve.md").write_text(table)
    plot = plot_rounds(rows, out / "improve.png")
    (out / RUN_POINTER).write_text(json.dumps({"run": rows[-1].run}) + "\n")
    name = f"improve-{config_hash(loop.run.saved)}"
    log_rounds(loop.run.logger, rows, plot, name=name, config=loop.run.saved, save_dir=out)
    print(f"\n{table}")
