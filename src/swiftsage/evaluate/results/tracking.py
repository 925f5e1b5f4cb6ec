"""Weights & Biases for evaluation runs: live metrics, tables, the plot and the records.

Used when ``logger=wandb`` (offline by default: ``wandb sync`` uploads later; ``mode``
``disabled`` writes nothing). The config is logged with every secret removed.
"""

from __future__ import annotations

import statistics
from collections.abc import Mapping
from dataclasses import asdict
from pathlib import Path
from typing import Any

from swiftsage.evaluate.play.records import EpisodeRecord
from swiftsage.evaluate.results.tables import Results


class WandbTracker:
    """One W&B run per evaluation."""

    def __init__(self, settings: Mapping[str, Any], *, name: str, config: dict[str, Any],
                 save_dir: Path) -> None:  # fmt: skip
        import wandb

        save_dir.mkdir(parents=True, exist_ok=True)
        self._wandb = wandb
        self.run = wandb.init(
            project=settings["project"], group=settings.get("group"), name=name,
            tags=[*(settings.get("tags") or []), "evaluate"], mode=settings["mode"],
            dir=str(save_dir), config=config, reinit="finish_previous",
        )  # fmt: skip
        self._scores: list[int] = []
        self._tokens = 0
        self._actions = 0

    @classmethod
    def from_config(cls, logger: Mapping[str, Any], *, name: str, config: dict[str, Any],
                    save_dir: Path) -> WandbTracker | None:  # fmt: skip
        """A tracker when ``logger/`` (a ``_target_`` node) is the W&B logger, else ``None``."""
        if not str(logger.get("_target_", "")).endswith("WandbLogger"):
            return None
        return cls(logger, name=name, config=config, save_dir=save_dir)

    def on_episode(self, record: EpisodeRecord) -> None:
        if record.status != "finished":
            self.run.log({"episodes/errors": 1})
            return
        self._scores.append(record.score)
        self._tokens += record.tokens
        self._actions += len(record.steps)
        self.run.log({
            "episode/score": record.score,
            "episode/actions": len(record.steps),
            "running/mean_score": statistics.mean(self._scores),
            "running/tokens": self._tokens,
            "running/tokens_per_action": self._tokens / max(self._actions, 1),
            "episodes/finished": len(self._scores),
        })  # fmt: skip

    def finish(self, results: Results, records: list[EpisodeRecord], plot: Path | None,
               episodes: Path) -> None:  # fmt: skip
        wandb = self._wandb
        rows = [asdict(row) for row in (*results.tasks, *results.groups)]
        columns = list(rows[0]) if rows else []
        self.run.log(
            {"results": wandb.Table(columns=columns, data=[list(r.values()) for r in rows])}
        )
        self.run.log({"episodes": wandb.Table(
            columns=["task", "variation", "status", "score", "actions", "tokens"],
            data=[[r.task_id, r.variation, r.status, r.score, len(r.steps), r.tokens]
                  for r in records],
        )})  # fmt: skip
        if plot is not None:
            self.run.log({"trajectories": wandb.Image(str(plot))})
        overall = results.groups[-1] if results.groups else None
        if overall is not None:
            self.run.summary.update({
                "overall_score": overall.score, "tokens_per_action": overall.tokens_per_action,
                "overall_score_low": overall.score_low, "overall_score_high": overall.score_high,
                f"overall_{results.scoring.other_episode}_score": overall.other_score,
                "overall_success": overall.success, "overall_fatal": overall.fatal,
                "overall_max_score": overall.max_score,
            })  # fmt: skip
        if results.other_overall is not None:
            self.run.summary["overall_score_other_mean"] = results.other_overall.score
        artifact = wandb.Artifact(f"episodes-{self.run.id}", type="episodes")
        artifact.add_file(str(episodes))
        self.run.log_artifact(artifact)
        self.run.finish()
