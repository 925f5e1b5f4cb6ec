"""A provider that answers from a table, served in-process through litellm's
custom-provider hook (``llm.custom_provider``).

A real provider does the same in :meth:`CannedAnswers.completion`: it calls its own client
and fills litellm's response with the text and the token usage. Everything around it — the
response cache, the budget, retries, usage records — is the backend's.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from swiftsage.llm.backend import load_litellm

litellm = load_litellm()


class CannedAnswers(litellm.CustomLLM):
    """The answer of the first ``answers`` key found in the last message, else ``default``."""

    def __init__(self, answers: Mapping[str, str], default: str) -> None:
        super().__init__()
        self.answers = dict(answers)
        self.default = default

    def completion(
        self, model: str, messages: list, model_response: Any, optional_params: dict, **_: Any
    ) -> Any:
        prompt = str(messages[-1]["content"])
        text = next((a for key, a in self.answers.items() if key in prompt), self.default)
        choice = model_response.choices[0]
        choice.message.content = text
        choice.finish_reason = "stop"
        model_response.model = model
        prompt_tokens, completion_tokens = len(prompt.split()), len(text.split())
        model_response.usage = litellm.Usage(
            prompt_tokens=prompt_tokens,
            completion_tokens=completion_tokens,
            total_tokens=prompt_tokens + completion_tokens,
        )
        return model_response
