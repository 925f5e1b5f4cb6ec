"""Sage's ``original`` style end to end over the real litellm client and the scripted server:
the re-prompt (C7), an answer that parses to nothing, and ``select_valid`` (C9)."""

from __future__ import annotations

from dataclasses import replace

import pytest

from helpers.golden import as_text, check_golden
from helpers.llm_server import Reply
from helpers.paths import GOLDEN
from helpers.sage_fixtures import DEMO_STORE, PLAN_TEXT, episode_state, original_state
from swiftsage.errors import ConfigError
from swiftsage.llm import LLM, RetryConfig
from swiftsage.sage import Plan, Sage
from swiftsage.sage.original import OriginalSage

CANDIDATES = ["pick up metal pot", "pick up thermometer"]


def scripted_llm(llm_server) -> LLM:
    return LLM("openai/scripted", api_base=llm_server.base_url, retry=RetryConfig(max_retries=0))


@pytest.fixture
def sage(compose_run, llm_server) -> Sage:
    return Sage.from_config(
        scripted_llm(llm_server), compose_run("prompt=sage_original").prompt, DEMO_STORE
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


def test_select_valid_can_strip_the_reply(compose_run, llm_server):
    prompt = compose_run("prompt=sage_original", "prompt.original.select.exact_reply=false").prompt
    sage = Sage.from_config(scripted_llm(llm_server), prompt, DEMO_STORE)
    llm_server.script(Reply(" pick up thermometer\n"))
    state = episode_state()
    assert sage.select_valid("x", CANDIDATES, None, state.look, "").action == "pick up thermometer"


def test_select_valid_needs_a_select_template(compose_run, llm_server):
    sage = Sage.from_config(scripted_llm(llm_server), compose_run().prompt, DEMO_STORE)
    with pytest.raises(ConfigError, match="prompt=sage_original"):
        sage.select_valid("x", CANDIDATES, None, "", "")
    assert llm_server.count == 0


# the prompts (golden renders) and the calls


@pytest.fixture
def offline_sage(compose_run) -> OriginalSage:
    """Renders only: its LLM is never called."""
    llm = LLM("openai/never-called", api_base="http://127.0.0.1:9/v1")
    return Sage.from_config(llm, compose_run("prompt=sage_original").prompt, DEMO_STORE)


def test_planning_prompt_golden(offline_sage):
    messages = offline_sage.plan_messages(original_state())
    check_golden("sage_original_v1_plan.txt", as_text(messages))


def test_lite_planning_prompt_golden(offline_sage):
    context = offline_sage.plan_context(original_state(), lite=True)
    messages = offline_sage.prompts.messages("plan", **context)
    check_golden("sage_original_v1_plan_lite.txt", as_text(messages))


def test_grounding_prompt_golden(offline_sage):
    plan = Plan(PLAN_TEXT, None)
    messages = offline_sage.ground_messages(original_state(), plan)
    check_golden("sage_original_v1_ground.txt", as_text(messages))


def test_golden_prompts_have_the_released_parts_in_order():
    """Independent of the wording: C2's and C3's parts, in the released order."""
    plan = (GOLDEN / "sage_original_v1_plan.txt").read_text()
    parts = [
        "Example task: ",
        "- (in kitchen) Action: pick up thermometer --> ",  # demo 1 in natural text
        "my task is to measure",
        "- 1. You move to the kitchen.",  # teleport → go (Swift's cleaning) → move
        "- 3. In kitchen, pick up thermometer --> You move the thermometer",
        "In bathroom: a ",  # rooms seen before, in first-visit order
        "In kitchen: a chair, a counter",
        "* Where I am now *: This room is called the living room.",
        "FOCUS on:  thermometer",
        '"teleport to bathroom"',  # Swift's hint
        "(kitchen) [open thermometer] --> The thermometer is not openable.\n(living room)",
        "Question 1:", "Question 2:", "Question 3:", "ONLY on these items: thermometer, "
        "unknown substance B!", "Question 4:", "Question 5:",
    ]  # fmt: skip
    positions = [plan.index(part) for part in parts]
    assert positions == sorted(positions)
    assert "In living room: " not in plan and plan.count("[open thermometer]") == 1  # a set
    lite = (GOLDEN / "sage_original_v1_plan_lite.txt").read_text()
    assert "- 3. In kitchen, You move the thermometer" in lite and "In bathroom: " not in lite
    ground = (GOLDEN / "sage_original_v1_ground.txt").read_text()
    parts = [
        "Example task 1: ",
        "- (in kitchen) Action: PICK(thermometer) --> ",
        "Example task 2: ",
        "- (in bathroom) Action: TELEPORT(kitchen) --> You teleport to the kitchen.",
        "- (in kitchen) Action: FOCUS(thermometer) --> You focus",  # the history (C3.8)
        "[open thermometer]",
        "A1: The thermometer",
        "What I see here now: This room is called the living room.",
        "- WAIT() : ", "- TELEPORT(room) : ", "- PICK(object) : ", "- FOCUS(object) : ",
        "FOCUS may be used only on these items: thermometer, unknown substance B .",
        "Action 1: [...] -->",
    ]  # fmt: skip
    positions = [ground.index(part) for part in parts]
    assert positions == sorted(positions)
    assert "OPEN(object)" not in ground  # not a type of demonstration 1 (C3.18)
    assert "OPEN(thermometer)" not in ground and "SEE()" not in ground  # nor in the history


@pytest.mark.parametrize(
    ("exclude_last_action_room", "left_out"), [(True, "kitchen"), (False, "living room")]
)
def test_rooms_seen_before_leave_out_the_last_actions_room(
    compose_run, exclude_last_action_room, left_out
):
    """[Q-17]: after a teleport the origin room is left out, the current one listed."""
    override = f"prompt.original.plan.exclude_last_action_room={exclude_last_action_room}"
    prompt = compose_run("prompt=sage_original", override).prompt
    sage = Sage.from_config(LLM("openai/never-called"), prompt, DEMO_STORE)
    full = original_state()
    teleported = replace(full, steps=full.steps[:6], locations=full.locations[:6])
    assert teleported.steps[-1].action == "teleport to living room"
    rooms = [r["room"] for r in sage.plan_context(teleported, lite=False)["rooms_before"]]
    assert rooms == [r for r in ("bathroom", "kitchen", "living room") if r != left_out]


def test_plan_then_ground_single_user_messages(sage, llm_server):
    answer = (
        "Action 1: TELEPORT(bathroom) --> You teleport to the bathroom.\n"
        "Action 2: PICK(unknown substance B) --> You move the unknown substance B to the box.\n"
        "Action 3: FOCUS(unknown substance B)"
    )
    llm_server.script(Reply(PLAN_TEXT), Reply(answer))
    state = original_state()
    grounding = sage.ground(state, sage.plan(state))
    assert grounding.actions == [
        "teleport to bathroom",
        "pick up unknown substance B",  # case kept
        "focus on unknown substance B",
    ]
    assert grounding.observations == [
        "teleport to bathroom",
        "move unknown substance B to box",
        None,
    ]
    assert not grounding.reprompted
    for request in llm_server.requests:
        assert [m["role"] for m in request["messages"]] == ["user"]
        assert request["temperature"] == 0


def test_an_answer_without_actions_is_reprompted_once(sage, llm_server):
    prose = "First go to the bathroom, then pick up the substance."
    llm_server.script(Reply(PLAN_TEXT), Reply(prose), Reply("Action 1: TELEPORT(bathroom) -->"))
    state = original_state()
    grounding = sage.ground(state, sage.plan(state))
    assert grounding.actions == ["teleport to bathroom"] and grounding.reprompted
    assert grounding.responses == (prose, "Action 1: TELEPORT(bathroom) -->")
    ground, retry = llm_server.requests[1]["messages"], llm_server.requests[2]["messages"]
    assert retry[:2] == [*ground, {"role": "assistant", "content": prose}]
    assert "teleport there first" in retry[2]["content"]  # C7
    assert "Action 1: [...] -->" in retry[2]["content"]


@pytest.mark.parametrize(
    "answers",
    [
        ("no idea", "still no idea"),
        ("Repeat WAIT() 3 times", "Repeat it"),  # the released code raises on the second
        ("- (in kitchen) Action: PICK(pot) -->", "Action 1: pick(pot)"),  # case
    ],
)
def test_two_answers_without_actions_give_an_empty_recorded_buffer(sage, llm_server, answers):
    llm_server.script(Reply(PLAN_TEXT), *(Reply(a) for a in answers))
    state = original_state()
    grounding = sage.ground(state, sage.plan(state))
    assert grounding.actions == [] and grounding.reprompted
    assert grounding.responses == answers and len(grounding.dropped) == 2
    assert llm_server.count == 3
    assert grounding.to_dict()["actions"] == []


def test_the_lite_plan_is_used_for_long_prompts_of_the_listed_models(compose_run, llm_server):
    def plan_request(*overrides: str) -> str:
        prompt = compose_run("prompt=sage_original", *overrides).prompt
        sage = Sage.from_config(scripted_llm(llm_server), prompt, DEMO_STORE)
        llm_server.script(Reply(PLAN_TEXT))
        sage.plan(original_state())
        return llm_server.requests[-1]["messages"][0]["content"]

    listed = "prompt.original.lite.models=[openai/scripted]"
    assert "In bathroom: " in plan_request()  # not a listed model: full
    assert "In bathroom: " in plan_request(listed)  # short: full
    lite = plan_request(listed, "prompt.original.lite.min_tokens=100")
    assert "In bathroom: " not in lite and "In kitchen, You move the thermometer" in lite


# demonstrations (C4) from our own train trajectories


def test_demonstrations_are_built_from_our_train_trajectories(compose_run, prepared_tiny):
    from swiftsage.config.paths import trajectory_store_dir
    from swiftsage.data.demos import shortest_successes
    from swiftsage.data.trajectories import TrajectoryStore

    def bank(*overrides: str) -> OriginalSage:
        cfg = compose_run("prompt=sage_original", "data=tiny", *overrides)
        store = trajectory_store_dir(prepared_tiny, cfg.data, cfg.env)
        return Sage.from_config(LLM("openai/never-called"), cfg.prompt, store), store

    sage, store = bank()
    for task_id in ("4-2", "7-1", "6-2"):
        demos = sage.structured_demos.for_task(task_id)
        gold = shortest_successes(TrajectoryStore(store), task_id, 2)
        assert len(demos) == 2 and [d.variation for d in demos] == [t.variation for t in gold]
        for demo, trajectory in zip(demos, gold, strict=True):
            assert demo.task == trajectory.task_description.strip()
            kept = [
                s.action.replace("go to ", "teleport to ", 1)
                if s.action.startswith("go to ")
                else s.action
                for s in trajectory.steps
                if not s.action.startswith(("open door", "close door", "look around"))
            ]
            steps = [line for line in demo.lines if line.kind == "step"]
            # nothing else is left out; each as the parser reads its formal call back
            # (wait1 → WAIT() → wait, pour a in b → POUR(a, b) → pour a into b)
            assert [line.action for line in steps] == [
                sage.recover(sage.formalize(a)) for a in kept
            ]
            for line in steps:
                assert sage.recover(line.formal) == line.action  # formal ↔ text
                assert line.room and "\n" not in line.observation
            assert demo.text.count("(in ") == len(steps)
    assert any("TELEPORT(" in d.text for d in sage.structured_demos.for_task("4-2"))
    again, _ = bank()
    assert again.structured_demos.for_task("6-2") == sage.structured_demos.for_task("6-2")
    single, _ = bank("prompt.demos.single=[6-2]")
    assert len(single.structured_demos.for_task("6-2")) == 1
    assert len(single.structured_demos.for_task("4-2")) == 2


def test_an_unknown_style_fails_at_composition_naming_the_valid_ones(compose_cfg):
    from hydra.errors import ConfigCompositionException

    with pytest.raises(ConfigCompositionException) as err:
        compose_cfg("prompt=sage_original", "prompt.style=released")
    assert "paper" in str(err.value.__cause__) and "original" in str(err.value.__cause__)
