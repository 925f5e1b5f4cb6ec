"""``python run.py recipe=prepare``: the Swift imitation dataset from ScienceWorld's oracle."""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig

from swiftsage.data.prepare import PreparedData, prepare_data


def prepare(cfg: DictConfig, output_dir: Path) -> PreparedData:
    """Collect, down-sample and format the data; print and save the statistics table."""
    prepared = prepare_data(
        cfg.data, cfg.env, Path(cfg.paths.artifacts), force=cfg.force, progress=cfg.progress
    )
    output_dir.mkdir(parents=True, exist_ok=True)
    (output_dir / "stats.md").write_text(prepared.stats_table)
    sizes = ", ".join(f"{split} {len(rows):,}" for split, rows in prepared.dataset.items())
    print(f"\nSwift dataset ({sizes} examples): {prepared.path}\n")
    print(prepared.stats_table)
    return prepared
