"""Keys the schemas gained after runs were made, with the value those runs played at.

One table keeps old runs working in both places where a new key could break them:

- a saved config (a run's ``config.yaml``, a bundle's) that lacks the key gets it when it
  is read (:func:`swiftsage.config.run.typed`);
- a run's identity leaves the key out at that value (:func:`without_added`), so the runs
  made before it existed keep their folder.

A value may depend on the node that holds the key: the class a shipped policy names.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from swiftsage.agents.config import SHIPPED_AGENT_CLASSES, SwitchPolicy
from swiftsage.sage.config import SHIPPED_SAGE_CLASSES, PromptStyle

AddedValue = Any  # a value, or a function of the node that holds the key


def _shipped_agent(node: Mapping[str, Any]) -> str:
    return SHIPPED_AGENT_CLASSES[SwitchPolicy(str(node["policy"]))]


def _shipped_sage(node: Mapping[str, Any]) -> str:
    style = node.get("style", PromptStyle.paper.value)
    return SHIPPED_SAGE_CLASSES[
        PromptStyle(style.value if isinstance(style, PromptStyle) else style)
    ]


ADDED_KEYS: dict[str, AddedValue] = {
    "validity": "accepted",  # agent/, agent.build, switch/, agent.rules
    "agent_class": _shipped_agent,  # switch/
    "critical_confidence": None,  # switch/
    "sage_class": _shipped_sage,  # prompt/ (Sage's)
    "formal_keeps_spaces": False,  # prompt.original
    "formal_literals": {},  # prompt.original
    "runtime": "torch",  # model/
    "ct2": {"compute_type": "default", "intra_threads": 0},  # model/ (unused by torch)
    "published": [],  # eval/
    "episodes": {},  # eval/
    "step_limits": {},  # eval/
    "limit_moves": True,  # eval/
    "variation_order": "first",  # data/
}


def added_value(key: str, node: Mapping[str, Any]) -> Any:
    """The value runs made before ``key`` existed played at, for the ``node`` holding it."""
    value = ADDED_KEYS[key]
    return value(node) if isinstance(value, Callable) else value  # type: ignore[arg-type]


def without_added(node: Any) -> Any:
    """``node`` (a plain container) without the :data:`ADDED_KEYS` at their added values."""
    if isinstance(node, dict):
        return {
            key: without_added(value)
            for key, value in node.items()
            if not (key in ADDED_KEYS and value == added_value(key, node))
        }
    if isinstance(node, list):
        return [without_added(value) for value in node]
    return node
