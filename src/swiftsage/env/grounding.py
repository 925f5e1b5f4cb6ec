"""Which actions count as valid, and what is sent for an action: the rules every agent uses.

The simulator's own test is :meth:`EnvView.accepts <swiftsage.env.view.EnvView.accepts>`
(its input parser, :mod:`swiftsage.env.validity`). On top of it:

* :func:`ground_go_to`: Swift learnt door-based ``go to X``; where only ``teleport to X``
  is accepted, that is what is sent;
* :func:`is_valid`: an action is valid when it, or what :func:`ground_go_to` sends for it,
  is accepted;
* :class:`Validity` names the two tests an agent may decide with: ``listed`` (exact
  membership in the valid list, the released code's test) or ``accepted`` (:func:`is_valid`);
  :func:`validity_test` gives either as a predicate;
* :func:`nearest_valid`: the paper's grounding for ReAct and Reflexion (§4.2, "the valid
  action with the minimal edit distance, if required"): a valid action is kept (a
  ``go to`` as its ``teleport to``), else the listed valid action at the smallest
  Levenshtein distance is taken (ties: the first in the simulator's order).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from enum import StrEnum

from rapidfuzz import process
from rapidfuzz.distance import Levenshtein

from swiftsage.env.view import EnvView

_GO_TO = "go to "


def _teleport(action: str) -> str | None:
    """``teleport to X`` for ``go to X``; ``None`` for any other action."""
    return "teleport to " + action.removeprefix(_GO_TO) if action.startswith(_GO_TO) else None


def ground_go_to(action: str, view: EnvView) -> str:
    """``teleport to X`` for ``go to X`` where only the teleport is accepted; else ``action``."""
    teleport = _teleport(action)
    if teleport is None or view.valid_actions is None:
        return action
    if view.accepts(teleport) and not view.accepts(action):
        return teleport
    return action


def is_valid(action: str, view: EnvView) -> bool:
    """Whether the simulator accepts ``action`` (or the ``teleport to`` it is sent as)."""
    return view.accepts(action) or view.accepts(ground_go_to(action, view))


class Validity(StrEnum):
    """Which test says that an action is valid in the current state."""

    listed = "listed"  # exact membership in the valid list, as the released code tested
    accepted = "accepted"  # the simulator's parser accepts it, or the teleport it is sent as


def validity_test(
    validity: Validity, view: EnvView, listed: Iterable[str] | None = None
) -> Callable[[str], bool]:
    """``validity`` as a predicate in ``view``: ``listed`` tests membership in ``listed``
    (default: the simulator's valid list), ``accepted`` is :func:`is_valid`."""
    if validity is Validity.listed:
        return frozenset(view.valid_actions or () if listed is None else listed).__contains__
    return lambda action: is_valid(action, view)


def validity_info(validity: Validity) -> dict[str, str]:
    """A step's ``info`` entry naming the test that decided it; none for ``accepted``, so
    that records keep the layout they had before the test had a name."""
    return {} if validity is Validity.accepted else {"validity": str(validity)}


@dataclass(frozen=True)
class Nearest:
    """A generated action grounded by edit distance."""

    action: str
    distance: int  # 0: valid as generated

    @property
    def exact(self) -> bool:
        return self.distance == 0


def nearest_valid(
    action: str, valid: Sequence[str], accepts: Callable[[str], bool] | None = None
) -> Nearest | None:
    """``action`` itself when valid, else its nearest listed valid action; ``None``: none
    valid. ``accepts`` is the validity test (default: membership in ``valid``)."""
    if not valid:
        return None
    accepts = accepts or valid.__contains__
    if accepts(action):
        return Nearest(action, 0)
    teleport = _teleport(action)
    if teleport is not None and accepts(teleport):
        return Nearest(teleport, 0)
    choice, distance, _ = process.extractOne(
        action.lower(), list(valid), scorer=Levenshtein.distance, processor=str.lower
    )
    return Nearest(choice, int(distance))
