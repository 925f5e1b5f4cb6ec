"""Entry point: ``python run.py [recipe=NAME] [+experiment=NAME] [overrides…]``."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.utils import instantiate
from omegaconf import DictConfig

from swiftsage.config import register_schemas
from swiftsage.errors import SwiftsageError
from swiftsage.jsonl import kept_records

register_schemas()


@hydra.main(version_base="1.3", config_path="conf", config_name="config")
def main(cfg: DictConfig) -> Any:
    """Compose the config and hand it to the chosen recipe."""
    recipe = instantiate(cfg.recipe)
    try:
        return recipe(cfg, Path(HydraConfig.get().runtime.output_dir))
    except SwiftsageError as err:
        print(f"error: {err}", file=sys.stderr)
        sys.exit(1)
    except KeyboardInterrupt:  # every record written so far is on disk, fsynced
        print(
            f"\ninterrupted: {kept_records()} episodes kept; rerun the same command to resume",
            file=sys.stderr,
        )
        sys.exit(130)


if __name__ == "__main__":
    main()
