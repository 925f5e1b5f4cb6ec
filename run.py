"""Entry point: ``python run.py [recipe=NAME] [+experiment=NAME] [overrides…]``."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf

from swiftsage.config import register_schemas
from swiftsage.config.help import help_page
from swiftsage.config.overrides import override_problems
from swiftsage.errors import SwiftsageError
from swiftsage.jsonl import kept_records

CONF = Path(__file__).resolve().parent / "conf"
register_schemas()
OmegaConf.register_new_resolver("swiftsage_help", lambda: help_page(CONF))  # --help's page


@hydra.main(version_base="1.3", config_path="conf", config_name="config")
def main(cfg: DictConfig) -> Any:
    """Compose the config and hand it to the chosen recipe."""
    recipe = instantiate(cfg.recipe)
    try:
        return recipe(cfg, Path(HydraConfig.get().runtime.output_dir))
    except SwiftsageError as err:
        for line in str(err).splitlines():  # a preflight lists one problem a line
            print(f"error: {line}", file=sys.stderr)
        sys.exit(1)
    except KeyboardInterrupt:  # every record written so far is on disk, fsynced
        print(
            f"\ninterrupted: {kept_records()} episodes kept; rerun the same command to resume",
            file=sys.stderr,
        )
        sys.exit(130)


def check_overrides(args: list[str]) -> None:
    """Stop, one line per problem, on overrides naming a missing option or unknown key."""
    problems = override_problems([a for a in args if "=" in a and not a.startswith("-")], CONF)
    for problem in problems:
        print(f"error: {problem}", file=sys.stderr)
    if problems:
        sys.exit(2)


def first_look() -> None:
    """``python run.py`` alone: the default run's plan, and the experiments to pick from."""
    page = help_page(CONF).replace("$$", "$")
    start = page.index("Experiments")
    print(page[start : page.index("\n\n", start)])
    print("\nStart one with `python run.py +experiment=NAME` (add recipe.dry_run=true to see its")
    print("plan first); `python run.py --help` lists every group and the common overrides.")


if __name__ == "__main__":
    check_overrides(sys.argv[1:])
    if len(sys.argv) == 1:  # nothing asked for: show the plan, start nothing
        sys.argv.append("recipe.dry_run=true")
        try:
            main()
        finally:
            first_look()
    else:
        main()
