"""The SwiftSage agent on real ScienceWorld episodes, with the real litellm client talking
to the scripted local server: every switch condition, and the buffer's failure limit."""

from types import SimpleNamespace

import pytest

from helpers.episodes import start_for
from helpers.llm_server import Reply
from recipes.evaluate import evaluate
from swiftsage.agents.swiftsage import SwiftSageAgent
from swiftsage.env.episode import StepRequest, take_step
from swiftsage.errors import ConfigError
from swiftsage.evaluate.play.records import EpisodeLog
from swiftsage.llm import LLM
from swiftsage.llm.config import RetryConfig
from swiftsage.phrases import PhraseMatcher
from swiftsage.sage.sage import Sage
from swiftsage.swift.candidates import Candidates
from swiftsage.swift.context import ContextBuilder

PLAN = "Q1: a non-living thing, e.g. the bowl in the kitchen.\nQ4: go to the kitchen.\nQ5: none."


class Episode:
    """Plays one real episode, standing in for the evaluator (with scripted Swift beams)."""

    def __init__(self, session, agent, task_id="4-2", variation=225):
        self.session, self.agent = session, agent
        self.view = start_for(session, agent, task_id, variation)
        self.context = agent.observe(self.view)

    def step(self, candidates=()):
        ranked = candidates if isinstance(candidates, Candidates) else Candidates(candidates)
        decision = self.agent.act(self.view, ranked)
        self.view = take_step(self.session, StepRequest(decision.action))
        self.context = self.agent.observe(self.view)
        return decision


def make_agent(compose_run, llm_server, *overrides: str) -> SwiftSageAgent:
    cfg = compose_run(*overrides)
    llm = LLM(
        "openai/scripted",
        api_base=llm_server.base_url,
        retry=RetryConfig(max_retries=0),
        cache=None,
    )
    sage = Sage.from_config(llm, cfg.prompt, trajectories=None)
    contexts = ContextBuilder.from_data_config(cfg.data)
    return SwiftSageAgent(contexts, sage, cfg.switch)


@pytest.fixture
def agent(compose_run, llm_server):
    return make_agent(compose_run, llm_server)


def test_swift_acts_while_nothing_is_wrong(session, agent, llm_server):
    episode = Episode(session, agent)
    assert episode.context.startswith("Your task is to find a(n) non-living thing")
    decision = episode.step(["look at bowl", "teleport to kitchen"])
    assert decision.module == "swift" and decision.action in ("look at bowl", "teleport to kitchen")
    assert llm_server.count == 0


def test_an_invalid_swift_action_hands_over_to_sage(session, agent, llm_server):
    llm_server.script(
        Reply(PLAN, prompt_tokens=700), Reply("Action 1: TELEPORT(kitchen)", prompt_tokens=500)
    )
    episode = Episode(session, agent)
    decision = episode.step(["fly to the moon", "dance"])
    assert decision.module == "sage" and decision.action == "teleport to kitchen"
    assert decision.info["reason"] == "invalid" and decision.info["buffer"] == 1
    assert [c["prompt_tokens"] for c in decision.llm_calls] == [700, 500]
    assert episode.view.observation == "You teleport to the kitchen."
    assert episode.context is not None  # the buffer is spent: Swift again


def test_a_critical_focus_waits_for_sage(session, agent, llm_server):
    llm_server.script(Reply(PLAN), Reply("Action 1: TELEPORT(kitchen)"))
    episode = Episode(session, agent)
    decision = episode.step(["focus on agent"])
    assert decision.info["reason"] == "critical" and decision.module == "sage"
    # once Sage has run, Swift may focus (on something valid) by itself
    focus = next(a for a in episode.view.valid_actions if a.startswith("focus on"))
    assert episode.step([focus]).module == "swift"


def test_a_confident_swift_takes_a_critical_focus_itself(session, compose_run, llm_server):
    """switch.critical_confidence: the first focus is Swift's when its beam is sure of it."""
    agent = make_agent(compose_run, llm_server, "switch.critical_confidence=0.9")
    episode = Episode(session, agent)
    focus = next(a for a in episode.view.valid_actions if a.startswith("focus on"))
    decision = episode.step(Candidates([focus, "look around"], [0.95, 0.01]))
    assert (decision.module, decision.action, llm_server.count) == ("swift", focus, 0)
    assert decision.info["candidate_probabilities"] == [0.95, 0.01]  # kept for a replay
    assert decision.info["confident_critical"] is True  # counted by the improvement report


def test_an_unsure_swift_still_hands_a_critical_focus_to_sage(session, compose_run, llm_server):
    agent = make_agent(compose_run, llm_server, "switch.critical_confidence=0.9")
    llm_server.script(Reply(PLAN), Reply("Action 1: TELEPORT(kitchen)"))
    episode = Episode(session, agent)
    focus = next(a for a in episode.view.valid_actions if a.startswith("focus on"))
    decision = episode.step(Candidates([focus], [0.89]))
    assert decision.info["reason"] == "critical" and decision.module == "sage"


def test_the_critical_confidence_needs_the_candidates_probabilities(
    session, compose_run, llm_server
):
    agent = make_agent(compose_run, llm_server, "switch.critical_confidence=0.9")
    episode = Episode(session, agent)
    focus = next(a for a in episode.view.valid_actions if a.startswith("focus on"))
    with pytest.raises(ValueError, match="probability of each Swift candidate"):
        episode.step([focus])


def test_the_paper_presets_never_record_candidate_probabilities(session, agent):
    decision = Episode(session, agent).step(Candidates(["look around"], [0.5]))
    assert decision.module == "swift" and "candidate_probabilities" not in decision.info
    assert "confident_critical" not in decision.info


@pytest.mark.parametrize("threshold", ["0", "1.5", "-0.2"])
def test_a_critical_confidence_outside_0_1_is_refused(compose_run, llm_server, threshold):
    with pytest.raises(ConfigError, match="a probability in"):
        make_agent(compose_run, llm_server, f"switch.critical_confidence={threshold}")


def test_the_released_switch_refuses_the_critical_confidence(compose_run):
    with pytest.raises(ConfigError, match="force_sage_after_swift_focus"):
        compose_run("switch=original", "switch.critical_confidence=0.9")


def test_an_exception_after_swifts_action_hands_over(session, agent, llm_server):
    episode = Episode(session, agent)
    episode.step(["teleport to kitchen"])
    assert episode.step(["mix bowl"]).module == "swift"  # valid, but it achieves nothing
    assert "does not appear to produce anything" in episode.view.observation
    llm_server.script(Reply(PLAN), Reply("Action 1: LOOK(bowl)"))
    decision = episode.step(["look at chair"])
    assert decision.info["reason"] == "exception" and decision.action == "look at bowl"


def test_being_stuck_for_five_steps_hands_over(session, agent, llm_server):
    episode = Episode(session, agent)
    episode.step(["teleport to kitchen"])
    looks = ["look at chair", "look at counter", "look at bowl", "look at painting", "look at soap"]
    for action in looks:  # five steps without reward: Swift keeps acting until then
        assert not agent.stuck()
        assert episode.step([action]).module == "swift"
    assert agent.stuck()
    llm_server.script(Reply(PLAN), Reply("Action 1: TELEPORT(hallway)"))
    decision = episode.step(["look at chair"])
    assert decision.info["reason"] == "stuck" and decision.action == "teleport to hallway"


def test_the_buffer_stops_after_two_consecutive_failures(session, agent, llm_server):
    buffer = [
        "TELEPORT(kitchen)",
        "PICK(unicorn)",
        "LOOK(bowl)",
        "OPEN(the moon)",
        "OPEN(the sun)",
        "LOOK(chair)",
    ]
    text = "\n".join(f"Action {i}: {a}" for i, a in enumerate(buffer, start=1))
    llm_server.script(Reply(PLAN), Reply(text))
    episode = Episode(session, agent)
    first = episode.step(["fly"])
    assert first.module == "sage" and first.info["buffer"] == 6
    assert first.info["candidates_valid"] == [False] and first.info["switch_reason"] == "invalid"
    assert first.info["plan"] == PLAN and len(first.info["buffer_actions"]) == 6
    assert first.info["buffer_event"] == "ran" and "buffer_dropped" not in first.info
    # PICK(unicorn) is invalid (one failure), LOOK(bowl) is next: still in the buffer
    assert episode.context is None and agent.buffer.failures == 1
    second = episode.step()
    assert second.action == "look at bowl" and agent.buffer.failures == 0
    assert second.info["buffer_dropped"] == [first.info["buffer_actions"][1]]
    # OPEN(the moon), OPEN(the sun): two failures in a row end the buffer before LOOK(chair)
    assert not agent.buffer and episode.context is not None
    swift = episode.step(["look at counter"])
    assert swift.module == "swift" and swift.info["candidates_valid"] == [True]
    assert swift.info["buffer_dropped"] == first.info["buffer_actions"][3:]
    assert llm_server.count == 2


def test_the_buffer_keeps_actions_the_simulator_accepts_in_any_spelling(session, agent, llm_server):
    llm_server.script(Reply(PLAN), Reply("Action 1: TELEPORT(Kitchen)\nAction 2: LOOK(the Bowl)"))
    episode = Episode(session, agent)
    first = episode.step(["fly"])
    assert first.action == "teleport to Kitchen" and first.action not in episode.view.valid_actions
    assert episode.view.observation == "You teleport to the kitchen."
    assert episode.context is None and agent.buffer.failures == 0  # "look at the Bowl" is kept
    assert episode.step().action == "look at the Bowl"
    assert episode.view.observation.startswith("a bowl")


def test_nothing_parsable_twice_falls_back_to_swift(session, agent, llm_server):
    llm_server.script(Reply(PLAN), Reply("I am not sure."), Reply("Still not sure."))
    episode = Episode(session, agent)
    decision = episode.step(["focus on agent"])
    assert decision.module == "swift" and decision.info["buffer"] == 0
    assert llm_server.count == 3  # plan, ground, one re-prompt
    assert decision.action == "focus on agent" or decision.action == "look around"


def test_the_switch_rules_come_from_config(compose_run):
    cfg = compose_run("switch.stuck_window=3", "switch.max_buffer_failures=1")
    contexts = ContextBuilder.from_data_config(cfg.data)
    agent = SwiftSageAgent(contexts, SimpleNamespace(), cfg.switch)  # type: ignore[arg-type]
    assert agent.switch.stuck_window == 3 and agent.switch.max_buffer_failures == 1
    assert agent.signals_exception("You can't do that.")
    assert not agent.signals_exception("The door is now open.")
    assert not agent.signals_exception("The stove is nothing special.")  # "not" as a word
    assert agent.signals_exception("NO KNOWN ACTION MATCHES THAT INPUT.")
    assert not PhraseMatcher([])("You can't do that.")  # no phrases: nothing is a failure


def test_swiftsage_end_to_end_with_the_tiny_policy(tiny_stack, compose_cfg, llm_server, tmp_path):
    """The evaluator runs SwiftSage: Swift (t5_tiny) batched, Sage over real HTTP."""

    def respond(body):
        prompt = body["messages"][-1]["content"]
        if "Action 1:" in prompt:
            return Reply("Action 1: TELEPORT(kitchen)\nAction 2: LOOK(bowl)", prompt_tokens=400)
        return Reply(PLAN, prompt_tokens=900)

    llm_server.responder = respond
    cfg = compose_cfg(
        *tiny_stack, "recipe=evaluate", "agent=swiftsage", "eval=smoke", "eval.tasks=[4-2]",
        "eval.variations_per_task=1", "eval.step_limit=12", "llm=vllm",
        "llm.model=openai/scripted", f"llm.api_base={llm_server.base_url}",
        "llm.retry.max_retries=0", f"paths.outputs={tmp_path}",
        f"llm.cache_dir={tmp_path / 'llm_cache'}",  # the server answers, not another test's cache
    )  # fmt: skip
    run = evaluate(cfg, tmp_path / "hydra")
    [record] = run.results.tasks
    assert record.episodes == 1 and run.summary.errors == 0
    [episode] = EpisodeLog(run.folder / "episodes.jsonl")
    modules = {step.module for step in episode.steps}
    assert "swift" in modules or "sage" in modules
    sage_steps = [s for s in episode.steps if s.info.get("sage_call")]
    assert sage_steps and all(s.tokens > 0 for s in sage_steps)
    assert llm_server.count >= 2 and record.tokens_per_action > 0 and record.sage_calls >= 1
