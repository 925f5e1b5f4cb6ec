"""The gold-path expert behind litellm's custom-provider hook (``llm=gold_expert``).

Sage calls it as it calls any LLM: the real litellm client, the response cache, the
budget and the call records all apply. Token counts are those of GPT-4's tokenizer, so
the cost columns read as what the same prompts would send to a real LLM; no price is
recorded (``cost_usd`` stays empty: the expert is not a priced model).
"""

from __future__ import annotations

from typing import Any

from swiftsage.improve.expert import GoldPathExpert
from swiftsage.llm.backend import filled_response, load_litellm

litellm = load_litellm()
_CustomLLM: Any = litellm.CustomLLM  # litellm is imported at run time, untyped here
TOKENIZER_MODEL = "gpt-4"


class GoldPathExpertLLM(_CustomLLM):
    """Chat completions answered by :class:`GoldPathExpert` from ``trajectories``."""

    def __init__(self, trajectories: str, actions_per_plan: int = 5) -> None:
        super().__init__()
        self.expert = GoldPathExpert(trajectories, actions_per_plan)

    def completion(
        self, model: str, messages: list, model_response: Any, optional_params: dict, **_: Any
    ) -> Any:
        text = self.expert.answer(messages)
        prompt_tokens = litellm.token_counter(model=TOKENIZER_MODEL, messages=messages)
        completion_tokens = litellm.token_counter(model=TOKENIZER_MODEL, text=text)
        return filled_response(model_response, model, text, prompt_tokens, completion_tokens)
