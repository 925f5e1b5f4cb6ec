"""Sage end to end over the real litellm client and the scripted server."""

from __future__ import annotations

import json
import shutil

import pytest

from helpers.llm_server import Reply
from helpers.sage_fixtures import DEMO_STORE, PLAN_TEXT, episode_state
from swiftsage.config.run import RunConfig
from swiftsage.errors import ConfigError
from swiftsage.llm import LLM, Budget, BudgetExceeded, RetryConfig
from swiftsage.sage import Sage

GROUNDING = (
    "Action 1: TELEPORT(bathroom)\n"
    "Action 2: PICK(unknown substance B)\n"
    "Action 3: FOCUS(unknown substance B)\n"
    "Action 4: GRAB(green box)"
)


@pytest.fixture
def sage(compose_run, llm_server) -> Sage:
    llm = LLM("openai/scripted", api_base=llm_server.base_url, retry=RetryConfig(max_retries=0))
    return Sage.from_config(llm, compose_run().prompt, DEMO_STORE)


def build_sage(cfg) -> Sage:
    """Sage as an evaluation run builds it from its config (``agent.parts: [sage]``)."""
    return RunConfig.of(cfg).parts().sage


def test_plan_then_ground_gives_an_action_buffer_and_usage(sage, llm_server):
    llm_server.script(
        Reply(PLAN_TEXT, prompt_tokens=900, completion_tokens=120),
        Reply(GROUNDING, prompt_tokens=1100, completion_tokens=40),
    )
    state = episode_state()
    plan = sage.plan(state)
    assert plan.text == PLAN_TEXT
    assert (plan.usage.prompt_tokens, plan.usage.completion_tokens) == (900, 120)
    grounding = sage.ground(state, plan)
    assert grounding.actions == [
        "teleport to bathroom",
        "pick up unknown substance B",
        "focus on unknown substance B",
    ]
    assert [d.reason for d in grounding.dropped] == ["unknown action type 'GRAB'"]
    assert not grounding.reprompted and grounding.usage[0].prompt_tokens == 1100
    plan_request, ground_request = (r["messages"] for r in llm_server.requests)
    assert "Q5 (handle exceptions)" in plan_request[-1]["content"]
    assert PLAN_TEXT in ground_request[-1]["content"]
    assert "Action 1: TELEPORT(hallway)" in ground_request[-1]["content"]  # the demo
    assert all(r["temperature"] == 0 for r in llm_server.requests)
    trace = json.loads(json.dumps({"plan": plan.to_dict(), "ground": grounding.to_dict()}))
    assert trace["ground"]["actions"] == grounding.actions
    assert trace["ground"]["usage"][0]["prompt_tokens"] == 1100
    assert trace["ground"]["dropped"] == [
        {"line": "Action 4: GRAB(green box)", "reason": "unknown action type 'GRAB'"}
    ]
    assert trace["plan"]["usage"]["completion_tokens"] == 120


def test_one_reprompt_when_nothing_parses(sage, llm_server):
    prose = "We should get the substance from the bathroom and measure it."
    llm_server.script(Reply(PLAN_TEXT), Reply(prose), Reply("Action 1: TELEPORT(bathroom)"))
    state = episode_state()
    grounding = sage.ground(state, sage.plan(state))
    assert grounding.actions == ["teleport to bathroom"]
    assert grounding.reprompted and len(grounding.usage) == 2
    assert grounding.responses == (prose, "Action 1: TELEPORT(bathroom)")
    assert [d.line for d in grounding.dropped] == [prose]
    retry = llm_server.requests[2]["messages"]
    assert retry[-2] == {"role": "assistant", "content": prose}
    assert "no allowed action found" in retry[-1]["content"]


def test_only_one_reprompt(sage, llm_server):
    llm_server.script(Reply(PLAN_TEXT), Reply("no idea"), Reply("still no idea"))
    state = episode_state()
    grounding = sage.ground(state, sage.plan(state))
    assert grounding.actions == [] and grounding.reprompted
    assert llm_server.count == 3


def test_the_budget_stops_sage_between_calls(compose_run, llm_server):
    llm_server.script(Reply(PLAN_TEXT, prompt_tokens=900, completion_tokens=100))
    llm = LLM(
        "openai/scripted",
        api_base=llm_server.base_url,
        budget=Budget(max_tokens=1000),
        retry=RetryConfig(max_retries=0),
    )
    sage = Sage.from_config(llm, compose_run().prompt, DEMO_STORE)
    state = episode_state()
    plan = sage.plan(state)
    with pytest.raises(BudgetExceeded):
        sage.ground(state, plan)
    assert llm_server.count == 1


def test_build_sage_wires_config_demos_and_cache(compose_cfg, llm_server, tmp_path):
    overrides = [
        "llm=vllm",
        f"llm.api_base={llm_server.base_url}",
        f"paths.artifacts={tmp_path}",
        "data=tiny",
    ]
    cfg = compose_cfg(*overrides)
    with pytest.raises(ConfigError, match="recipe=prepare"):
        build_sage(cfg)
    shutil.copytree(DEMO_STORE, RunConfig.of(cfg).trajectories)
    sage = build_sage(cfg)
    llm_server.script(Reply(PLAN_TEXT), Reply(GROUNDING))
    state = episode_state()
    first = sage.ground(state, sage.plan(state))
    again = build_sage(cfg)  # a rerun: every call replays from the cache
    second = again.ground(state, again.plan(state))
    assert llm_server.count == 2
    assert second.actions == first.actions and all(u.cached for u in second.usage)
    assert "TELEPORT(hallway)" in llm_server.requests[1]["messages"][-1]["content"]


def test_without_demos_no_trajectories_are_needed(compose_cfg, llm_server, tmp_path):
    cfg = compose_cfg(
        "llm=vllm",
        f"llm.api_base={llm_server.base_url}",
        f"paths.artifacts={tmp_path}",
        "prompt.demos.count=0",
    )
    sage = build_sage(cfg)
    llm_server.script(Reply(PLAN_TEXT), Reply(GROUNDING))
    state = episode_state()
    assert len(sage.ground(state, sage.plan(state)).actions) == 3
    assert "An example" not in llm_server.requests[1]["messages"][-1]["content"]
