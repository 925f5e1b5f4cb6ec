"""Which input strings the simulator accepts: ScienceWorld 1.2.3's input parser, in Python.

The valid-action list (``getValidActionObjectCombinations``) names each object by one
chosen referent, so many inputs the simulator accepts are not in it verbatim (``focus on
thermometer in inventory``, ``move unknown substance B to green box``, any letter case),
and it lists objects inside closed containers that the parser cannot see. What the
simulator accepts is decided by ``scienceworld.input.InputParser.parse``:

1. the input is lower-cased and tokenised: whitespace runs become one space and the
   stop words ``a``, ``an``, ``the`` are dropped;
2. every trigger of every action definition is tried: a trigger is a sequence of
   word alternatives (``pick up`` | ``get`` | ``take``) and object slots; each is matched
   as a plain string prefix of the rest of the input (then trimmed), a slot by any
   referent of any object the parser sees: the objects accessible from the agent's room
   and inventory, hidden ones included (every object of the world for oracle actions,
   i.e. ``teleport to``); an object's referents are its names, each also followed by
   ``in``/``on`` and a name of its container, lower-cased and tokenised like the input;
3. no reading: ``No known action matches that input.``; one: it runs; several: the
   simulator asks which was meant (the session answers ``0``). An input is accepted when
   it has a reading.

While an ambiguity question is pending, only an option number is accepted.

:class:`ParserTable` holds what step 2 needs for one state (the triggers and the
referents), read from the JVM by :meth:`~swiftsage.env.session.ScienceWorldSession.parser_table`;
:meth:`ParserTable.accepts` then answers for any string without the simulator.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass

STOP_WORDS = frozenset({"a", "an", "the"})  # InputParser.stopWords
_JAVA_SPACE = re.compile(r"[ \t\n\x0b\f\r]+")  # Java's regex \s
_JAVA_TRIM = "".join(chr(c) for c in range(33))  # String.trim: every char <= U+0020
_CHOICE = re.compile(r"[+-]?\d+")  # what String.toInt reads
_UNTIDY = re.compile(r"(?:^|[ \t\n\x0b\f\r])(?:an?|the)(?:[ \t\n\x0b\f\r]|$)|[\x00-\x1f]|  |^ | $")


def simulator_text(text: str) -> str:
    """``text`` as the parser reads it: lower case, single spaces, no articles."""
    text = text.lower()
    if not _UNTIDY.search(text):
        return text
    tokens = _JAVA_SPACE.sub(" ", text.strip(_JAVA_TRIM)).split(" ")
    return " ".join(t for t in tokens if t not in STOP_WORDS)


@dataclass(frozen=True)
class Trigger:
    """One way to write an action: word alternatives (a tuple) and object slots (``None``)."""

    action: str
    parts: tuple[tuple[str, ...] | None, ...]
    oracle: bool = False  # its slots take any object of the world, not only visible ones


@dataclass(frozen=True)
class Reading:
    """How an input matched a trigger: the trigger and the referent filling each slot."""

    trigger: Trigger
    referents: tuple[str, ...]


@dataclass(frozen=True)
class ParserTable:
    """What the simulator's parser matches against in one state."""

    triggers: tuple[Trigger, ...] = ()
    referents: frozenset[str] = frozenset()  # tokenised; objects the agent can reach
    world_referents: frozenset[str] = frozenset()  # tokenised; every object (oracle slots)
    choices: int = 0  # > 0: an ambiguity question with this many options is pending

    @classmethod
    def from_raw(
        cls,
        triggers: Iterable[Trigger],
        referents: Iterable[str],
        world_referents: Iterable[str] = (),
        choices: int = 0,
    ) -> ParserTable:
        """A table from referents as the JVM lists them (lower case, not yet tokenised);
        the world's referents include the reachable ones."""
        seen = frozenset(map(simulator_text, referents))
        return cls(tuple(triggers), seen, seen | set(map(simulator_text, world_referents)), choices)

    def accepts(self, action: str) -> bool:
        """Whether the simulator accepts ``action`` (runs it or asks which reading)."""
        if self.choices:
            return _CHOICE.fullmatch(action) is not None and 0 <= int(action) < self.choices
        return next(self.readings(action), None) is not None

    def readings(self, action: str) -> Iterator[Reading]:
        """Every reading of ``action`` (none while an ambiguity question is pending)."""
        if self.choices:
            return
        text = simulator_text(action)
        for trigger in self.triggers:
            names = self.world_referents if trigger.oracle else self.referents
            for referents in self._fill(text, trigger.parts, names):
                yield Reading(trigger, referents)

    def _fill(
        self, text: str, parts: Sequence[tuple[str, ...] | None], names: frozenset[str]
    ) -> Iterator[tuple[str, ...]]:
        """Referent tuples with which ``parts`` consume all of ``text`` (populateHelper)."""
        if not parts:
            if not text.strip(_JAVA_TRIM):
                yield ()
            return
        head, rest = parts[0], parts[1:]
        if head is None:
            prefixes = (text[:n] for n in range(len(text) + 1))
            for name in (p for p in prefixes if p in names):
                for tail in self._fill(text[len(name) :].strip(_JAVA_TRIM), rest, names):
                    yield (name, *tail)
            return
        for words in head:
            if text.startswith(words):
                yield from self._fill(text[len(words) :].strip(_JAVA_TRIM), rest, names)

    def canonical(self, action: str, listed: Sequence[str]) -> str | None:
        """The entry of ``listed`` (the valid-action list) that is ``action`` written the
        simulator's way, if any: ``action`` itself, else the first entry that reads as the
        same text (letter case, spacing and articles aside). ``None`` when ``action`` is
        not accepted or is accepted under a spelling the list does not use."""
        if not self.accepts(action):
            return None
        if action in listed:
            return action
        text = simulator_text(action)
        for entry in listed:
            if simulator_text(entry) == text:
                return entry
        return None
