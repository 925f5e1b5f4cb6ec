"""Command-line overrides checked against the options and schemas before Hydra composes.

Hydra lets ``+key=value`` add any key, even inside a group whose schema would refuse it,
and its "Could not find" and struct errors neither name a near miss nor the key as typed.
:func:`override_problems` checks every override of a schema-typed group's keys and every
option picked for a group, and says what is wrong in one line each, with a "did you mean"
for near misses; :func:`unknown_keys` checks a composed group node against its schema.
"""

from __future__ import annotations

import dataclasses
import difflib
import types
import typing
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from hydra.core.override_parser.overrides_parser import OverridesParser
from omegaconf import DictConfig

from swiftsage.config.schema import GROUP_SCHEMAS


def did_you_mean(word: str, choices: Iterable[str]) -> str:
    """`` (did you mean X?)`` for the closest of ``choices``, or nothing."""
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f" (did you mean {close[0]}?)" if close else ""


def group_options(conf_dir: Path) -> dict[str, list[str]]:
    """Every config group under ``conf_dir`` and its options (the YAML files' names)."""
    return {
        str(folder.relative_to(conf_dir)): sorted(p.stem for p in folder.glob("*.yaml"))
        for folder in sorted(p for p in conf_dir.rglob("*") if p.is_dir())
        if any(folder.glob("*.yaml"))
    }


def _dataclass_of(hint: Any) -> type | None:
    """The dataclass a field's type hint names (``X``, ``X | None``), else ``None``."""
    if dataclasses.is_dataclass(hint) and isinstance(hint, type):
        return hint
    if typing.get_origin(hint) in (typing.Union, types.UnionType):
        found = [_dataclass_of(arg) for arg in typing.get_args(hint)]
        return next((f for f in found if f is not None), None)
    return None


def _fields(schema: type) -> dict[str, Any]:
    """A dataclass's field names and their resolved type hints."""
    hints = typing.get_type_hints(schema)
    return {f.name: hints[f.name] for f in dataclasses.fields(schema)}


def _path_problem(path: Sequence[str], schemas: Sequence[type]) -> tuple[int, list[str]] | None:
    """``None`` when ``path`` is a key of one of ``schemas``; else how far it got and the
    keys offered at the part that failed."""
    best: tuple[int, list[str]] = (-1, [])
    for schema in schemas:
        current: type | None = schema
        for depth, part in enumerate(path):
            if current is None:  # a dict or plain field: any key below it
                return None
            found = _fields(current)
            if part not in found:
                if depth > best[0]:
                    best = (depth, sorted(found))
                break
            current = _dataclass_of(found[part])
        else:
            return None
    return best


def _key_problem(typed: str, key: str) -> str | None:
    """What is wrong with the override of ``key`` (written ``typed``), if anything."""
    parts = key.split(".")
    if len(parts) < 2 or parts[0] not in GROUP_SCHEMAS:
        return None
    problem = _path_problem(parts[1:], list(GROUP_SCHEMAS[parts[0]].values()))
    if problem is None:
        return None
    depth, offered = problem
    prefix = ".".join(parts[: depth + 1])
    unknown = parts[depth + 1]
    hint = did_you_mean(unknown, offered)
    hint = hint.replace("mean ", f"mean {prefix}.") if hint else ""
    added = " (a `+` cannot add keys to a schema-typed group)" if typed.startswith("+") else ""
    return f"{typed}: {prefix} has no key {unknown!r}{hint}{added}"


def override_problems(overrides: Sequence[str], conf_dir: Path) -> list[str]:
    """One line per override that names a missing option or a key no schema has; an
    override Hydra cannot parse is left for Hydra to report."""
    parser = OverridesParser.create()
    options = group_options(conf_dir)
    problems = []
    for line in overrides:
        try:
            (override,) = parser.parse_overrides([line])
        except Exception:  # Hydra's parser reports its own syntax errors best
            continue
        if override.is_delete():
            continue
        key = override.key_or_group
        typed = override.get_key_element()  # as written: +eval.x, ++llm.y
        if key in options and override.package is None:
            values: list[object] = (
                list(override.sweep_string_iterator())
                if override.is_sweep_override()
                else [override.value()]
            )
            for value in values:
                if isinstance(value, str) and value not in options[key]:
                    problems.append(
                        f"{typed}={value}: no such option{did_you_mean(value, options[key])}; "
                        f"choose from {', '.join(options[key])}"
                    )
            continue
        problem = _key_problem(typed, key)
        if problem is not None:
            problems.append(problem)
    return problems


def unknown_keys(node: DictConfig, schema: type, prefix: str) -> list[str]:
    """The keys of the composed ``node`` (at ``prefix``) that ``schema`` does not have, at
    any depth of nested schemas (e.g. added with ``+`` or by an experiment)."""
    found = _fields(schema)
    unknown = []
    for key in map(str, node):
        name = f"{prefix}.{key}"
        if key not in found:
            unknown.append(f"{name}{did_you_mean(key, found)}")
            continue
        inner = _dataclass_of(found[key])
        child = node._get_node(key)  # no interpolation is resolved
        if inner is not None and isinstance(child, DictConfig) and not child._is_none():
            unknown += unknown_keys(child, inner, name)
    return unknown
