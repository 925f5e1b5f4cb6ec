"""The baselines' parts without an episode: configs, subgoal thoughts from real oracle
trajectories, demonstrations, answer parsing, edit-distance grounding, trial records."""

import shutil

import pytest
from hydra.errors import ConfigCompositionException
from hydra.utils import instantiate

from helpers.paths import CONF, TRAJECTORIES
from helpers.tiers import COMPOSES_EVERY_OPTION
from swiftsage.baselines.demos import TrajectoryDemos, demos_from_config
from swiftsage.baselines.parsing import parse_candidates, parse_step
from swiftsage.baselines.subgoals import SubgoalWriter
from swiftsage.baselines.turns import Turn, recent
from swiftsage.config.run import RunConfig
from swiftsage.data.trajectories import Trajectory
from swiftsage.env.grounding import nearest_valid
from swiftsage.errors import ConfigError
from swiftsage.evaluate.play.records import EpisodeRecord, StepLog, TrialRecord
from swiftsage.evaluate.results.tables import summarize
from swiftsage.jsonl import read_lines
from swiftsage.templates import TemplateSet


def _trajectories() -> list[Trajectory]:
    return [Trajectory.from_dict(r) for r in read_lines(TRAJECTORIES / "train" / "2-1.jsonl")]


# -- configs ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("agent", "prompt", "row"),
    [
        ("saycan", "saycan_paper", "saycan_gpt4"),
        ("react", "react_paper", "react_gpt4"),
        ("reflexion", "reflexion_paper", "reflexion_gpt4"),
        ("sage_only", "sage_paper", None),
    ],
)
def test_each_baseline_selects_its_prompt(compose_cfg, agent, prompt, row):
    cfg = compose_cfg(f"agent={agent}")
    assert (cfg.agent.name, cfg.prompt.name, cfg.agent.paper_row) == (agent, prompt, row)
    assert callable(instantiate(cfg.agent.build))  # constructible with no runtime parts


BASELINE_PROMPTS = {
    "saycan_paper": "saycan",
    "react_paper": "react",
    "reflexion_paper": "reflexion",
    "saycan_original": "saycan",
    "react_original": "react",
    "reflexion_original": "reflexion",
}


def test_every_prompt_option_is_tested_here_or_with_sage():
    from helpers.golden import SAGE_PROMPTS

    options = sorted(p.stem for p in (CONF / "prompt").glob("*.yaml"))
    assert sorted([*SAGE_PROMPTS, *BASELINE_PROMPTS]) == options


@COMPOSES_EVERY_OPTION
@pytest.mark.parametrize("option", sorted(BASELINE_PROMPTS))
def test_every_baseline_prompt_builds_its_agent(compose_run, option):
    from swiftsage.agents.react import ReActAgent
    from swiftsage.agents.reflexion import ReflexionAgent
    from swiftsage.agents.saycan import SayCanAgent

    build = {
        "saycan": lambda prompt: SayCanAgent(None, prompt, reranker=None),
        "react": lambda prompt: ReActAgent(None, prompt),
        "reflexion": lambda prompt: ReflexionAgent(None, prompt),
    }
    prompt = compose_run(f"agent={BASELINE_PROMPTS[option]}", f"prompt={option}").prompt
    assert prompt.name == option and prompt.version >= 1
    agent = build[BASELINE_PROMPTS[option]](prompt)  # its templates compile
    assert agent.text.name == f"{option}@v{prompt.version}"


def test_reflexion_extends_the_react_prompt(compose_cfg):
    react, reflexion = compose_cfg("agent=react").prompt, compose_cfg("agent=reflexion").prompt
    assert reflexion.act == react.act and reflexion.subgoals == react.subgoals
    assert react.reflect == "" and "did not complete it" in reflexion.reflect


@pytest.mark.parametrize(
    ("experiment", "agent", "llm", "row"),
    [
        ("saycan_gpt4", "saycan", "gpt4", "saycan_gpt4"),
        ("react_gpt4", "react", "gpt4", "react_gpt4"),
        ("reflexion_gpt4", "reflexion", "gpt4", "reflexion_gpt4"),
        ("saycan_chatgpt", "saycan", "gpt35", "saycan_chatgpt"),
        ("react_chatgpt", "react", "gpt35", "react_chatgpt"),
        ("reflexion_chatgpt", "reflexion", "gpt35", "reflexion_chatgpt"),
    ],
)
def test_experiments_show_the_papers_row(compose_cfg, experiment, agent, llm, row):
    from swiftsage.evaluate.results.paper import PAPER_SCORES

    cfg = compose_cfg(f"+experiment={experiment}")
    assert (cfg.agent.name, cfg.llm.name, cfg.agent.paper_row) == (agent, llm, row)
    assert cfg.agent.paper_row in PAPER_SCORES and cfg.eval.name == "test10"
    assert cfg.recipe._target_ == "recipes.pipeline.pipeline"


@pytest.mark.parametrize(
    "override",
    ["prompt.history.max_stepz=3", "prompt.demos.count=two", "prompt.subgoals.phrasez=[]"],
)
def test_prompt_typos_fail_at_composition(compose_cfg, override):
    with pytest.raises(ConfigCompositionException):
        compose_cfg("agent=react", override)


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (("agent=react", "prompt=saycan_paper"), "needs a prompt of its kind .prompt=react_paper"),
        (("agent=saycan", "prompt=sage_paper"), "demonstrations need a baseline's prompt"),
        (("agent=swiftsage", "prompt=react_paper"), "builds Sage, which needs one of Sage's"),
    ],
)
def test_an_agent_refuses_another_agents_prompt_when_the_config_is_read(
    compose_cfg, overrides, message
):
    with pytest.raises(ConfigError, match=message):
        RunConfig.of(compose_cfg(*overrides))


def test_a_broken_template_names_its_key():
    class Source:
        act = "{% for x in %}"

    with pytest.raises(ConfigError, match=r"prompt\.act \(p@v1\), line 1"):
        TemplateSet(Source(), ["act"], "p@v1")


# -- subgoals and demonstrations --------------------------------------------------------


@pytest.fixture
def writer(compose_run):
    prompt = compose_run("agent=react").prompt
    templates = TemplateSet(prompt.subgoals, ("plan", "next"), "react_paper@v1")
    return SubgoalWriter(prompt.subgoals, templates)


def test_subgoals_end_at_rewarded_actions_that_are_not_movements(writer):
    trajectory = _trajectories()[1]  # 18 steps; the last, wait1, earns nothing
    segments = writer.segments(trajectory.steps)
    assert [s.subgoal for s in segments] == [
        "pick up the thermometer in the kitchen",
        "focus on the thermometer",
        "pick up the unknown substance B in the living room",
        "focus on the unknown substance B",
        "use the thermometer on the unknown substance B",
        "put the unknown substance B in the purple box",
    ]
    assert segments[0].steps[-1].action == "pick up thermometer"
    assert sum(len(s.steps) for s in segments) == len(trajectory.steps) - 1  # wait1 dropped
    plan = writer.plan_thought(segments)
    assert plan.startswith("To solve the task I need to: (1) pick up the thermometer")
    assert plan.endswith("(6) put the unknown substance B in the purple box.")
    assert writer.next_thought(segments, 1) == (
        "Step 1 of 6 is done (pick up the thermometer in the kitchen). "
        "Next I need to focus on the thermometer."
    )


def test_a_run_without_rewards_has_no_subgoals(writer):
    steps = [s for s in _trajectories()[1].steps if s.reward == 0]
    assert writer.segments(steps) == []


def test_an_action_no_phrase_covers_falls_back(writer):
    assert writer.phrase("flip the coin") == 'do "flip the coin"'
    assert writer.phrase("move metal pot to stove") == "put the metal pot in the stove"


def test_demos_are_the_shortest_train_runs_with_thoughts(compose_run):
    prompt = compose_run("agent=react").prompt
    demos = demos_from_config(TRAJECTORIES, prompt)
    first, second = demos.for_task("2-1")
    assert (first.variation, second.variation) == (1, 0)  # 18 steps before 22
    assert first.turns[0].thought.startswith("To solve the task I need to:")
    actions = [t.action for t in first.turns if not t.thought]
    assert "open door to kitchen" not in actions and actions[0] == "go to hallway"
    assert sum(1 for t in first.turns if t.thought) == 6
    assert demos.for_task("4-2") == ()  # no train shard for it: no example, a warning


def test_saycan_demos_have_no_thoughts_and_respect_max_steps(compose_run):
    prompt = compose_run("agent=saycan", "prompt.demos.max_steps=20").prompt
    [only] = demos_from_config(TRAJECTORIES, prompt).for_task("2-1")
    assert not any(t.thought for t in only.turns)
    assert only.actions == 14  # 18 steps, of which 4 open doors (skipped)
    cut = compose_run("agent=saycan", "prompt.demos.max_steps=5").prompt
    [short] = demos_from_config(TRAJECTORIES, cut).for_task("2-1")
    assert short.truncated and short.actions == 5


def test_missing_trajectories_say_how_to_make_them(compose_run, tmp_path):
    prompt = compose_run("agent=react").prompt
    with pytest.raises(ConfigError, match="recipe=prepare"):
        TrajectoryDemos(tmp_path / "none", prompt.demos)


def test_the_store_copy_feeds_the_factory_path(compose_run, tmp_path):
    from swiftsage.agents.config import Part

    run = compose_run("agent=react", f"paths.artifacts={tmp_path}")
    shutil.copytree(TRAJECTORIES, run.trajectories)
    assert len(run.parts().build([Part.demos])["demos"].for_task("2-1")) == 2


# -- parsing and grounding ---------------------------------------------------------------


def test_candidates_are_read_from_the_shapes_llms_write():
    text = "```\n1. Teleport to kitchen.\n2) `pick up thermometer`\n- Action: look around\n"
    text += "3. teleport to kitchen\n4. a\n5. b\n6. c\n```"
    got = parse_candidates(text, 5)
    assert got.actions == ("Teleport to kitchen", "pick up thermometer", "look around", "a", "b")
    assert any("repeated" in d for d in got.dropped) and any(
        "more than 5" in d for d in got.dropped
    )
    assert parse_candidates("", 5).dropped == ("empty answer",)


def test_a_react_answer_is_a_thought_or_an_action():
    assert parse_step("> think: find the bowl first\nmore", "think:").thought == (
        "find the bowl first"
    )
    assert parse_step("Think: x", "think:").thought == "x"
    assert parse_step("Action: open fridge.", "think:").action == "open fridge"
    assert parse_step("", "think:").problem == "empty answer"
    assert parse_step("think:   ", "think:").problem == "empty thought"


def test_a_near_miss_is_grounded_to_the_nearest_valid_action():
    valid = ("teleport to kitchen", "teleport to hallway", "look around", "open door to kitchen")
    got = nearest_valid("teleprot to kitchn", valid)
    assert got.action == "teleport to kitchen" and got.distance == 3 and not got.exact
    assert nearest_valid("look around", valid).exact
    assert nearest_valid("go to hallway", valid).action == "teleport to hallway"
    assert nearest_valid("anything", ()) is None


def test_recent_keeps_the_last_actions_and_their_thoughts():
    turns = [Turn("a1"), Turn(thought="t"), Turn("a2"), Turn("a3")]
    assert recent(turns, 2) == turns[2:]
    assert recent(turns, 3) == turns and recent(turns, None) == turns and recent(turns, 0) == []


# -- trial records ---------------------------------------------------------------------------


def _steps(*scores, tokens=100):
    call = {"prompt_tokens": tokens, "completion_tokens": 0}
    return [StepLog("a", "a", "o", s, 0, "reflexion", (call,)) for s in scores]


def test_trials_round_trip_and_old_records_still_load():
    steps = _steps(10, 40, 25, 50)
    trials = (
        TrialRecord(40, 2, ({"prompt_tokens": 300, "completion_tokens": 20},), {"trial": 1}),
        TrialRecord(50, 2),
    )
    record = EpisodeRecord("4-2", 0, "reflexion", "h", "finished", 50, tuple(steps), trials=trials)
    data = record.to_dict()
    assert EpisodeRecord.from_dict(data) == record
    assert record.tokens == 4 * 100 + 320
    assert record.reported_steps == record.steps[2:]
    old = {k: v for k, v in data.items() if k != "trials"}
    assert EpisodeRecord.from_dict(old).trials == ()
    single = EpisodeRecord("4-2", 0, "react", "h", "finished", 50, tuple(steps))
    assert "trials" not in single.to_dict() and single.reported_steps == single.steps


def test_results_charge_reflections_to_the_actions():
    steps = _steps(0, 0, 100, tokens=1000)
    trials = (TrialRecord(0, 2, ({"prompt_tokens": 500, "completion_tokens": 100},)),
              TrialRecord(100, 1))  # fmt: skip
    record = EpisodeRecord("4-2", 0, "reflexion", "h", "finished", 100, tuple(steps),
                           trials=trials)  # fmt: skip
    [row] = summarize([record], "reflexion", "reflexion_gpt4").tasks
    assert row.tokens_per_action == pytest.approx((3000 + 600) / 3)
    assert row.score == 100 and row.paper == 87.27
