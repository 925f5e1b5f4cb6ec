"""Sage's ``original`` style end to end over the real litellm client and the scripted server:
the re-prompt (C7), an answer that parses to nothing, and ``select_valid`` (C9)."""

from __future__ import annotations

import pytest

from llm_server import Reply
from sage_fixtures import DEMO_STORE, episode_state
from swiftsage.errors import ConfigError
from swiftsage.llm import LLM, RetryConfig
from swiftsage.sage import Sage

CANDIDATES = ["pick up metal pot", "pick up thermometer"]


def scripted_llm(llm_server) -> LLM:
    return LLM("openai/scripted", api_base=llm_server.base_url, retry=RetryConfig(max_retries=0))


@pytest.fixture
def sage(compose_cfg, llm_server) -> Sage:
    return Sage.from_config(
        scripted_llm(llm_server), compose_cfg("prompt=sage_original").prompt, DEMO_STORE
    )


def test_select_valid_takes_a_reply_equal_to_a_candidate(sage, llm_server):
    llm_server.script(Reply("pick up metal pot", prompt_tokens=300, completion_tokens=4))
    state = episode_state()
    chosen = sage.select_valid(
        "pick up pot", CANDIDATES, "move pot to inventory", state.look, state.inventory
    )
    assert chosen.action == "pick up metal pot"
    assert (chosen.usage.prompt_tokens, chosen.usage.completion_tokens) == (300, 4)
    (request,) = llm_server.requests
    assert [m["role"] for m in request["messages"]] == ["user"]  # C1.3: no system message
    prompt = request["messages"][0]["content"]
    assert "- pick up metal pot\n- pick up thermometer\n" in prompt
    assert "move pot to inventory" in prompt and "'pick up pot'" in prompt
    assert prompt.rstrip().endswith("Selected action:")
    assert "\n \t - - a chair" in prompt  # the look, cleaned twice (C9.2)
    assert "the agent" not in prompt and request["temperature"] == 0


@pytest.mark.parametrize(
    "reply", ["pick up metal pot.", " pick up metal pot", "Pick up metal pot", "none", ""]
)
def test_select_valid_rejects_a_reply_that_is_not_exactly_a_candidate(sage, llm_server, reply):
    llm_server.script(Reply(reply))
    state = episode_state()
    chosen = sage.select_valid("pick up pot", CANDIDATES, None, state.look, state.inventory)
    assert chosen.action is None and chosen.reply == reply
    assert "goal is this: None" in llm_server.requests[0]["messages"][0]["content"]


def test_select_valid_can_strip_the_reply(compose_cfg, llm_server):
    prompt = compose_cfg("prompt=sage_original", "prompt.original.select.exact_reply=false").prompt
    sage = Sage.from_config(scripted_llm(llm_server), prompt, DEMO_STORE)
    llm_server.script(Reply(" pick up thermometer\n"))
    state = episode_state()
    assert sage.select_valid("x", CANDIDATES, None, state.look, "").action == "pick up thermometer"


def test_select_valid_needs_a_select_template(compose_cfg, llm_server):
    sage = Sage.from_config(scripted_llm(llm_server), compose_cfg().prompt, DEMO_STORE)
    with pytest.raises(ConfigError, match="prompt=sage_original"):
        sage.select_valid("x", CANDIDATES, None, "", "")
    assert llm_server.count == 0
