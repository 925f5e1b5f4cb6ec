"""Sage: LLM planning and grounding into an action buffer (paper §3.3, appendix B.2)."""

from swiftsage.sage.actions import ActionError, ActionTable, ActionType
from swiftsage.sage.config import ActionTypeConfig, DemoConfig, MemoryConfig, PromptConfig
from swiftsage.sage.demos import Demo, DemoBank
from swiftsage.sage.memory import Memory, SageState, build_memory, parse_look
from swiftsage.sage.parser import Dropped, ParsedAction, ParseResult, parse_actions
from swiftsage.sage.prompts import SagePrompts
from swiftsage.sage.sage import Grounding, Plan, Sage, Selection

__all__ = [
    "ActionError",
    "ActionTable",
    "ActionType",
    "ActionTypeConfig",
    "Demo",
    "DemoBank",
    "DemoConfig",
    "Dropped",
    "Grounding",
    "Memory",
    "MemoryConfig",
    "ParseResult",
    "ParsedAction",
    "Plan",
    "PromptConfig",
    "Sage",
    "SagePrompts",
    "SageState",
    "Selection",
    "build_memory",
    "parse_actions",
    "parse_look",
]
