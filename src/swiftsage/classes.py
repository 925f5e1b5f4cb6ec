"""Classes a config names by their dotted path (``switch.agent_class``, ``prompt.sage_class``)."""

from __future__ import annotations

from typing import TypeVar

from hydra.utils import get_class

from swiftsage.errors import ConfigError

T = TypeVar("T")


def named_class(path: str, base: type[T], key: str) -> type[T]:
    """The class at ``path``, which must be ``base`` or derive from it; ``key`` names the
    config setting in the error."""
    try:
        found = get_class(path)
    except (ImportError, ValueError) as err:
        raise ConfigError(f"{key}: cannot import {path!r} ({err})") from None
    if not issubclass(found, base):
        raise ConfigError(f"{key}: {path!r} is not a {base.__name__}")
    return found
