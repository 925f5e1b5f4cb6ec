"""The formal action types (``PICK(x)``, ``POUR(a, b)``…) and their ScienceWorld forms.

The table comes from the ``prompt/`` config, so the types the grounding prompt lists and
the types the parser accepts are one list. It converts both ways: formal → ScienceWorld
(``POUR(a, b)`` → ``pour a into b``) and ScienceWorld → formal (for demonstrations).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from swiftsage.errors import ConfigError

_PLACEHOLDER = re.compile(r"\{(\d+)\}")


class ActionError(ValueError):
    """A formal action that cannot be written in ScienceWorld terms (the reason)."""


def normalise_name(name: str) -> str:
    """``pick up`` / ``Pick-Up`` / ``PICK_UP`` → ``PICK_UP``."""
    return re.sub(r"[\s\-]+", "_", name.strip()).upper()


def _arity(template: str) -> int:
    indices = sorted({int(i) for i in _PLACEHOLDER.findall(template)})
    if indices != list(range(len(indices))):
        raise ConfigError(f"action template {template!r}: use {{0}}, {{1}}… without gaps")
    return len(indices)


def _reader(template: str, case_sensitive: bool) -> re.Pattern[str]:
    """An anchored pattern reading ``template``'s arguments (each as long as possible)."""
    parts = _PLACEHOLDER.split(template)
    regex = "".join(
        re.escape(part) if i % 2 == 0 else f"(?P<a{part}>.+)" for i, part in enumerate(parts)
    )
    return re.compile(rf"^{regex}$", 0 if case_sensitive else re.IGNORECASE)


@dataclass(frozen=True)
class ActionType:
    """One formal type: its ScienceWorld template for each number of arguments."""

    name: str
    forms: dict[int, str]

    def render(self, args: Sequence[str]) -> str:
        """The ScienceWorld action; a type with only a no-argument form ignores arguments."""
        if len(args) in self.forms:
            return self.forms[len(args)].format(*args)
        if list(self.forms) == [0]:
            return self.forms[0]
        counts = " or ".join(str(n) for n in sorted(self.forms))
        raise ActionError(f"{self.name} takes {counts} argument(s), got {len(args)}")

    def formal(self, args: Sequence[str]) -> str:
        return f"{self.name}({', '.join(args)})"


class ActionTable:
    """Look-ups by name or alias, and the ScienceWorld phrasings each type reads.

    ``case_sensitive`` tables read ScienceWorld phrasings only in the case written (the
    released code's ``formalize_action``); :meth:`find_exact` looks names up as written.
    ``keep_spaces`` tables read an action's spaces as written (runs of spaces inside an
    argument stay; else they collapse to one). ``literals`` pair whole formal actions with
    whole ScienceWorld ones (``CHOOSE(0)`` ↔ ``0``), tried before any type.
    """

    def __init__(
        self,
        types: Iterable[Any],
        *,
        case_sensitive: bool = False,
        keep_spaces: bool = False,
        literals: dict[str, str] | None = None,
    ) -> None:
        self.keep_spaces = keep_spaces
        self.literals = dict(literals or {})
        self._literal_formal = {action: formal for formal, action in self.literals.items()}
        self.types: list[ActionType] = []
        self._by_name: dict[str, ActionType] = {}
        self._by_spelling: dict[str, ActionType] = {}
        readers: list[tuple[int, int, re.Pattern[str], ActionType]] = []
        for spec in types:
            forms: dict[int, str] = {}
            for template in [*spec.forms, *getattr(spec, "write_only", ())]:
                arity = _arity(template)
                if arity in forms:
                    raise ConfigError(
                        f"action type {spec.name}: two forms take {arity} argument(s)"
                    )
                forms[arity] = template
            if not forms:
                raise ConfigError(f"action type {spec.name} has no ScienceWorld form")
            action_type = ActionType(normalise_name(spec.name), forms)
            for name in [spec.name, *spec.aliases]:
                key = normalise_name(name)
                if key in self._by_name:
                    raise ConfigError(f"action type name or alias {name!r} is used twice")
                self._by_name[key] = action_type
                self._by_spelling[name] = action_type
            self.types.append(action_type)
            for template in [*spec.forms, *spec.reads]:
                literal = len(_PLACEHOLDER.sub("", template))
                pattern = _reader(template, case_sensitive)
                readers.append((literal, len(readers), pattern, action_type))
        # the most specific phrasing first ("use {0} on {1}" before "use {0}"), then table order
        readers.sort(key=lambda item: (-item[0], item[1]))
        self._readers = [(pattern, action_type) for _, _, pattern, action_type in readers]

    def find(self, name: str) -> ActionType | None:
        return self._by_name.get(normalise_name(name))

    def find_exact(self, name: str) -> ActionType | None:
        """The type whose name or alias is spelled exactly ``name`` (``PICK_UP``, not ``pick``)."""
        return self._by_spelling.get(name)

    def read(self, action: str) -> tuple[ActionType, list[str]] | None:
        """The formal type and arguments of a ScienceWorld action string, if any."""
        for pattern, action_type in self._readers:
            groups = self._match(pattern, action)
            if groups is not None:
                return action_type, [groups[f"a{i}"] for i in range(len(groups))]
        return None

    def _match(self, pattern: re.Pattern[str], action: str) -> dict[str, str] | None:
        """The arguments ``pattern`` reads in ``action``: with ``keep_spaces`` as written
        (a form without arguments matches the stripped action), else space-normalised."""
        if not self.keep_spaces:
            match = pattern.match(" ".join(action.split()))
            return {k: v.strip() for k, v in match.groupdict().items()} if match else None
        match = pattern.match(action) or (
            pattern.match(action.strip()) if not pattern.groups else None
        )
        return match.groupdict() if match else None

    def to_formal(self, action: str) -> str | None:
        """``pour a in b`` → ``POUR(a, b)``; ``None`` when no type reads it."""
        if action.strip() in self._literal_formal:
            return self._literal_formal[action.strip()]
        found = self.read(action)
        return found[0].formal(found[1]) if found else None

    def literal_action(self, formal: str) -> str | None:
        """The ScienceWorld action a whole formal literal stands for (``CHOOSE(0)`` → ``0``)."""
        return self.literals.get(formal.strip())
