"""Golden renders of the Sage prompts, the memory augmentation and the demonstrations."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest
from hydra.errors import ConfigCompositionException

from helpers.golden import SAGE_PROMPTS, as_text, check_golden
from helpers.paths import GOLDEN
from helpers.sage_fixtures import DEMO_STORE, PLAN_TEXT, episode_state
from helpers.tiers import COMPOSES_EVERY_OPTION
from swiftsage.data.trajectories import Trajectory
from swiftsage.errors import ConfigError
from swiftsage.sage import ActionTable, DemoBank, SagePrompts, build_memory, parse_look


@pytest.fixture(scope="module")
def prompt(compose_run):
    return compose_run().prompt


@pytest.fixture(scope="module")
def table(prompt):
    return ActionTable(prompt.action_types)


def test_planning_prompt_golden(prompt):
    memory = build_memory(episode_state(), prompt.memory)
    check_golden("sage_paper_v1_plan.txt", as_text(SagePrompts(prompt).plan(memory)))


def test_grounding_prompt_golden(prompt, table):
    memory = build_memory(episode_state(), prompt.memory)
    demos = DemoBank(DEMO_STORE, table, prompt.demos).for_task("2-1")
    messages = SagePrompts(prompt).ground(memory, PLAN_TEXT, demos)
    check_golden("sage_paper_v1_ground.txt", as_text(messages))


def test_golden_prompts_hold_what_the_paper_asks_for(prompt):
    """Independent of the exact wording: the parts §3.3 and appendix B.2 require."""
    plan = (GOLDEN / "sage_paper_v1_plan.txt").read_text()
    for question in ("Q1 (locate objects)", "Q2 (track objects)", "Q3 (plan subgoals)"):
        assert question in plan
    assert "Q4 (track progress)" in plan and "Q5 (handle exceptions)" in plan
    assert "pick up thermometer [location: kitchen]" in plan
    assert "- bathroom: " in plan and "unknown substance B" in plan  # an earlier room
    assert "Already focused on: thermometer" in plan
    assert "open thermometer [location: kitchen] --> The thermometer is not openable." in plan
    ground = (GOLDEN / "sage_paper_v1_ground.txt").read_text()
    for action_type in prompt.action_types:
        assert f"- {action_type.signature}: " in ground
    assert PLAN_TEXT in ground
    assert "Action 1: TYPE(arguments)" in ground
    assert "Action 1: TELEPORT(hallway)" in ground  # the train demo, in formal style


def test_memory_augmentation(prompt):
    memory = build_memory(episode_state(), prompt.memory)
    assert memory.room == "living room" and memory.step == 8
    assert [r.room for r in memory.rooms_seen] == ["bathroom", "kitchen"]
    assert all("the agent" not in r.objects for r in memory.rooms_seen)
    assert [h.room for h in memory.history][:3] == ["bathroom", "kitchen", "kitchen"]
    assert memory.focused == ("thermometer",)
    assert [f.action for f in memory.failed] == ["open thermometer", "pick up unknown substance"]
    assert memory.inventory[0] == "an orange"
    assert len(memory.recent) == 8 and len(memory.history) == 8


def test_memory_windows_follow_the_config(prompt):
    cfg = replace(prompt.memory, plan_history=3, ground_history=2, failed_actions=1)
    memory = build_memory(episode_state(), cfg)
    assert [h.index for h in memory.history] == [6, 7, 8]
    assert [h.index for h in memory.recent] == [7, 8]
    assert [f.action for f in memory.failed] == ["pick up unknown substance"]


def test_parse_look_reads_rooms_and_the_outside():
    outside = "This outside location is called the outside. Here you see: \n\tthe agent\n\tan axe\n"
    assert parse_look(outside).room == "outside"
    assert parse_look(outside).objects == ("the agent", "an axe")
    assert parse_look("nothing like a look").room == ""


def _store_with(tmp_path: Path, split: str, trajectories: list[Trajectory]) -> Path:
    shard = tmp_path / split / "2-1.jsonl"
    shard.parent.mkdir(parents=True, exist_ok=True)
    shard.write_text("".join(json.dumps(t.to_dict()) + "\n" for t in trajectories))
    return tmp_path


def _fixture_trajectories() -> list[Trajectory]:
    lines = (DEMO_STORE / "train" / "2-1.jsonl").read_text().splitlines()
    return [Trajectory.from_dict(json.loads(line)) for line in lines]


def test_demos_use_the_shortest_successful_train_trajectory(prompt, table):
    short, long = sorted(_fixture_trajectories(), key=lambda t: len(t.steps))
    assert len(short.steps) < len(long.steps)
    (demo,) = DemoBank(DEMO_STORE, table, prompt.demos).for_task("2-1")
    assert demo.variation == short.variation and not demo.truncated
    assert demo.task == short.task_description.strip()
    assert not any(a.startswith("OPEN(door") for a in demo.actions)  # skip_prefixes


def test_demos_never_read_other_splits(prompt, table, tmp_path):
    trajectories = _fixture_trajectories()
    _store_with(tmp_path, "dev", [replace(t, split="dev") for t in trajectories])
    _store_with(tmp_path, "test", [replace(t, split="test") for t in trajectories])
    assert DemoBank(tmp_path, table, prompt.demos).for_task("2-1") == ()


def test_demos_skip_failures_cut_long_runs_and_drop_doors(prompt, table, tmp_path):
    short, long = sorted(_fixture_trajectories(), key=lambda t: len(t.steps))
    failed = replace(short, variation=99, steps=short.steps[:3], status="incomplete")
    _store_with(tmp_path, "train", [failed, long])
    cfg = replace(prompt.demos, max_actions=4, count=2)
    (demo,) = DemoBank(tmp_path, table, cfg).for_task("2-1")
    assert demo.variation == long.variation and demo.truncated
    assert demo.actions == (
        "TELEPORT(kitchen)",
        "PICK(thermometer)",
        "FOCUS(thermometer in inventory)",
        "TELEPORT(hallway)",
    )
    assert DemoBank(tmp_path, table, prompt.demos).for_task("9-9") == ()


def test_a_missing_demo_store_says_how_to_make_it(prompt, table, tmp_path):
    with pytest.raises(ConfigError, match="recipe=prepare"):
        DemoBank(tmp_path / "nope", table, prompt.demos)


def test_template_mistakes_are_config_errors(prompt):
    broken = replace(prompt, plan="{% for x in %}")
    with pytest.raises(ConfigError, match=r"prompt.plan \(sage_paper@v1\), line 1"):
        SagePrompts(broken)
    unknown = replace(prompt, plan="{{ task }} {{ histroy }}")
    memory = build_memory(episode_state(), prompt.memory)
    with pytest.raises(ConfigError, match="histroy"):
        SagePrompts(unknown).plan(memory)


@COMPOSES_EVERY_OPTION
@pytest.mark.parametrize("option", SAGE_PROMPTS)
def test_every_prompt_option_composes(compose_cfg, option):
    cfg = compose_cfg(f"prompt={option}")
    assert cfg.prompt.name == option and cfg.prompt.version >= 1
    SagePrompts(cfg.prompt)
    ActionTable(cfg.prompt.action_types)


def test_prompt_typos_fail_at_composition(compose_cfg):
    with pytest.raises(ConfigCompositionException):
        compose_cfg("prompt.memory.ground_histroy=5")
