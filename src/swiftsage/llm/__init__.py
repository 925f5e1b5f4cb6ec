"""The LLM layer: litellm calls with a response cache, retries, a budget and usage records.

Importing this package does not import litellm; the first call does.
"""

from swiftsage.llm.backend import LLM
from swiftsage.llm.budget import Budget, Spend
from swiftsage.llm.cache import ResponseCache, cache_key
from swiftsage.llm.config import BudgetConfig, LLMConfig, RetryConfig
from swiftsage.llm.credentials import read_api_key, redact_secrets
from swiftsage.llm.errors import BudgetExceeded, LLMError, LLMTimeout, MissingCredentials
from swiftsage.llm.records import CallRecord, Completion

__all__ = [
    "LLM",
    "Budget",
    "BudgetConfig",
    "BudgetExceeded",
    "CallRecord",
    "Completion",
    "LLMConfig",
    "LLMError",
    "LLMTimeout",
    "MissingCredentials",
    "ResponseCache",
    "RetryConfig",
    "Spend",
    "cache_key",
    "read_api_key",
    "redact_secrets",
]
