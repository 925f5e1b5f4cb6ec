"""What the benchmarks share: the config the CLI composes, and the tiny offline Swift.

Every benchmark runs on ``conf/`` as ``python run.py`` composes it (workers, JVM options,
protocols), never on settings of its own; the evaluation benchmarks start from
:func:`tiny_stack`: data=tiny prepared and a t5_tiny Swift trained by the recipes, both
reused once made (under ``artifacts/``, or ``paths.artifacts=…``).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from hydra import compose, initialize_config_dir
from omegaconf import DictConfig

ROOT = Path(__file__).resolve().parents[1]
CONF = ROOT / "conf"
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]  # the recipes; the tests' scripted LLM server

from recipes.prepare import prepare_run  # noqa: E402
from recipes.train import train_run  # noqa: E402
from swiftsage.config import register_schemas  # noqa: E402
from swiftsage.config.assembly import assemble_agents  # noqa: E402
from swiftsage.config.run import RunConfig  # noqa: E402

# the tiny offline stack: three short tasks, a ~1 M-parameter T5 trained on the CPU
TINY = ("data=tiny", "model=t5_tiny", "trainer=cpu", "logger=none", "trainer.max_steps=100",
        "progress=false")  # fmt: skip

__all__ = ["TINY", "assemble_agents", "compose_config", "compose_run", "prepare_run", "tiny_stack"]

register_schemas()


def compose_config(*overrides: str) -> DictConfig:
    """The root config of ``python run.py OVERRIDES``."""
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return compose("config", overrides=list(overrides))


def compose_run(*overrides: str) -> RunConfig:
    """That config's groups as schema objects, as a recipe reads them."""
    return RunConfig.of(compose_config(*overrides))


def tiny_stack(*overrides: str) -> RunConfig:
    """The config of ``overrides`` on the tiny stack, its dataset prepared and its Swift
    trained (both reused when they exist)."""
    run = compose_run(*TINY, *overrides)
    prepare_run(run)
    train_run(run, Path(tempfile.mkdtemp()))
    return run
