"""Playing episodes: the runner, one evaluation run, its records, shards and progress,
and human play (:mod:`~swiftsage.evaluate.play.human`)."""

from __future__ import annotations

from typing import NoReturn

from swiftsage.errors import ConfigError


def refuse_evaluate(**_: object) -> NoReturn:
    """``agent=human``'s ``build``: a person plays through ``recipe=play``, not the runner."""
    raise ConfigError(
        "agent=human is a person at a terminal: play with `python run.py recipe=play "
        "eval.tasks=[TASK]` instead of recipe=evaluate"
    )
