"""``python run.py recipe=verify bundle=PATH``: replay a bundle offline and check it."""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from swiftsage.config.assembly import assemble_agents
from swiftsage.config.run import RunConfig
from swiftsage.evaluate.reproduce.bundle import read_bundle
from swiftsage.evaluate.reproduce.verify import VerifyReport, stage_replay, verify_bundle


def replay_config(saved: DictConfig, workdir: Path, workers: int) -> DictConfig:
    """A bundle's config pointed at ``workdir``: its own cache and oracle store, offline,
    ``workers`` simulators, Swift's candidates as recorded (no batching)."""
    cfg = OmegaConf.create(OmegaConf.to_container(saved))
    cfg.paths.artifacts = str(workdir / "artifacts")
    cfg.paths.outputs = str(workdir / "outputs")
    cfg.env.num_workers = workers
    cfg.eval.batch_swift = False
    cfg.progress = False
    if cfg.agent.uses_llm:
        cfg.llm.cache = True
        cfg.llm.cache_only = True
        cfg.llm.cache_dir = str(workdir / "llm_cache")
    return cfg  # type: ignore[return-value]


def replay_bundle(path: Path, workdir: Path, *, workers: int = 1) -> VerifyReport:
    """Replay every episode of the bundle at ``path`` in ``workdir``; compare each with
    its record."""
    bundle = read_bundle(path)
    run = RunConfig.of(replay_config(bundle.config, Path(workdir), workers))
    stage_replay(bundle, Path(run.llm.cache_dir) if run.agent.uses_llm else None,
                 run.trajectories)  # fmt: skip
    make_agent, _ = assemble_agents(run, load_swift=False)
    settings = run.eval.settings_for(run.env, run.agent)
    return verify_bundle(bundle, workdir, make_agent, env=run.env, settings=settings)


def verify(cfg: DictConfig, output_dir: Path, *, workers: int = 1) -> VerifyReport:
    """Replay every episode of ``cfg.bundle``; write and print the per-episode report."""
    output_dir.mkdir(parents=True, exist_ok=True)
    report = replay_bundle(Path(cfg.bundle), output_dir / "replay", workers=workers)
    text = report.markdown()
    (output_dir / "verify.md").write_text(text)
    print(text)
    return report
