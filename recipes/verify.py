"""``python run.py recipe=verify bundle=PATH``: replay a bundle offline and check it."""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig

from swiftsage.evaluate.verify import VerifyReport, verify_bundle


def verify(cfg: DictConfig, output_dir: Path, *, workers: int = 1) -> VerifyReport:
    """Replay every episode of ``cfg.bundle``; write and print the per-episode report."""
    output_dir.mkdir(parents=True, exist_ok=True)
    report = verify_bundle(Path(cfg.bundle), output_dir / "replay", num_workers=workers)
    text = report.markdown()
    (output_dir / "verify.md").write_text(text)
    print(text)
    return report
