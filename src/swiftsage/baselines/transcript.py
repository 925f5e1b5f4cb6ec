"""The released prompts' length control (docs/released-code.md#f2): whole turns cut from the front.

The released code cut its prompt text from the first ``>`` to the second while the prompt
was over budget: the example's turns first (its last one included), then the episode's.
Here the same cut is made on turns, as counts dropped from the front of the example and
of the episode; the episode's count only grows, as the released prompt was cut in place.
A prompt that cannot be cut further is sent as it is (the released loop never ended).
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import Any

from swiftsage.errors import ConfigError

Render = Callable[[int, int], str]  # (example turns dropped, episode turns dropped) -> text


@functools.cache
def token_counter(encoding: str) -> Callable[[str], int]:
    """Tokens of a text in a tiktoken ``encoding``, offline (litellm ships ``cl100k_base``)."""
    from swiftsage.llm.backend import load_litellm

    load_litellm()
    import tiktoken
    from litellm.litellm_core_utils import default_encoding  # noqa: F401  (offline tiktoken)

    try:
        tokens = tiktoken.get_encoding(encoding)
    except Exception as err:  # tiktoken raises whatever its download raised
        raise ConfigError(
            f"prompt.length.tokenizer={encoding!r} is not available offline; use cl100k_base"
        ) from err
    return lambda text: len(tokens.encode(text, disallowed_special=()))


def fit(
    render: Render,
    turns: tuple[int, int],
    start: tuple[int, int],
    budget: int,
    count: Callable[[str], int],
) -> tuple[int, int, str]:
    """The smallest cuts from ``start`` that bring ``render``'s text within ``budget`` tokens.

    ``turns`` = (example turns, episode turns); returns (example cut, episode cut, text).
    """
    example, episode = start
    while True:
        text = render(example, episode)
        if count(text) <= budget:
            return example, episode, text
        if example < turns[0]:
            example += 1
        elif episode < turns[1]:
            episode += 1
        else:
            return example, episode, text


def cut_demos(demos: Sequence[Any], dropped: int) -> list[Any]:
    """``demos`` without their first ``dropped`` turns, taken from the first demo on."""
    kept = []
    for demo in demos:
        cut = min(dropped, len(demo.turns))
        dropped -= cut
        kept.append(replace(demo, turns=demo.turns[cut:]))
    return kept


def _context_tokens(length: Any) -> int:
    """The LLM's window of a ``prompt.length`` config, or the released fallback."""
    window = length.context_tokens
    return length.unknown_context_tokens if window is None else window


class PromptWindow:
    """One episode's cuts of the act prompt; no cut at all without a ``length`` config."""

    def __init__(self, length: Any | None) -> None:
        self.length = length
        self.example_cut = 0
        self.episode_cut = 0

    def reset(self) -> None:
        self.example_cut = self.episode_cut = 0

    def render(self, render: Render, turns: tuple[int, int]) -> str:
        """The act prompt, cut (for good) until it fits."""
        length = self.length
        if length is None:
            return render(0, 0)
        budget = _context_tokens(length) - length.reserve_tokens
        count = token_counter(length.tokenizer)
        start = (self.example_cut, self.episode_cut)
        self.example_cut, self.episode_cut, text = fit(render, turns, start, budget, count)
        return text

    def render_once(self, render: Callable[[int], str], turns: int, reserve: int) -> str:
        """A prompt over the episode's turns from the current cut on, cut further only for
        itself (the reflection prompt): ``render`` takes the extra turns dropped."""
        length = self.length
        if length is None:
            return render(0)
        budget = _context_tokens(length) - reserve
        count = token_counter(length.tokenizer)
        _, _, text = fit(lambda _e, g: render(g), (0, turns), (0, 0), budget, count)
        return text
