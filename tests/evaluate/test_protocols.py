"""Other harnesses' protocols as eval/ options: TALES, AgentGym, AgentBoard."""

from __future__ import annotations

import pytest

from swiftsage.config.identity import run_identity
from swiftsage.config.run import RunConfig
from swiftsage.errors import ConfigError
from swiftsage.evaluate.play.evaluation import protocol_card, published_note, select_episodes
from swiftsage.tasks import TASK_IDS, TASKS

OPTIONS = ("tales", "agentgym", "agentboard")


@pytest.fixture(scope="module")
def protocols(compose_run):
    """Each option's ``eval`` group, composed once."""
    return {name: compose_run(f"eval={name}").eval for name in OPTIONS}


def test_tales_plays_every_task_once_for_100_actions_without_simplifications(protocols):
    protocol = protocols["tales"]
    assert list(protocol.episodes) == list(TASK_IDS)
    assert all(len(variations) == 1 for variations in protocol.episodes.values())
    assert (protocol.step_limit, protocol.limit_moves, protocol.simplifications) == (
        100, False, "",
    )  # fmt: skip
    episodes = [(t, v[0]) for t, v in protocol.episodes.items()]
    card = protocol_card(protocol, episodes)
    assert "30 test episodes over 30 tasks" in card and "simplifications `none`" in card
    assert "agent actions only" in card and "Max column" in card


def test_published_rows_print_beside_ours_and_leave_the_run_folder_alone(compose_cfg, protocols):
    (line,) = published_note(protocols["tales"])
    for row in ("o3 (medium) 93 ", "claude-3.7-sonnet 72.4", "gpt-4o 61.4",
                "Llama-3.1-8B-Instruct 15.7", "table.md, line 16"):  # fmt: skip
        assert row in line
    assert "GPT-4-Turbo 14.38" in published_note(protocols["agentgym"])[0]
    assert published_note(protocols["agentboard"]) == []
    tales = run_identity(RunConfig.of(compose_cfg("agent=oracle", "eval=tales")))
    moved = run_identity(
        RunConfig.of(compose_cfg("agent=oracle", "eval=tales", "eval.published=[]"))
    )
    assert tales == moved and "published" not in tales["eval"]


@pytest.mark.parametrize("option", ["agentgym", "agentboard"])
def test_protocols_without_published_items_ask_for_them(protocols, env_config, option):
    protocol = protocols[option]
    with pytest.raises(ConfigError, match=rf"eval={option} selects no episodes: list them"):
        select_episodes(protocol, env_config)


def test_agentgym_and_agentboard_settings_are_their_sources(protocols):
    agentgym = protocols["agentgym"]
    assert (agentgym.step_limit, agentgym.limit_moves, agentgym.simplifications) == (
        100, True, "",
    )  # fmt: skip
    board = protocols["agentboard"]
    assert (board.step_limit, board.limit_moves) == (30, True)
    assert set(board.simplifications.split(",")) == {
        "selfWateringFlowerPots", "openContainers", "openDoors", "noElectricalAction",
    }  # fmt: skip
    assert "issue #49" in agentgym.notes and "Pass@k" in agentgym.notes


@pytest.mark.integration
def test_tales_items_are_each_tasks_first_test_variation(session, protocols):
    listed = protocols["tales"].episodes
    for task in TASKS:
        session.load(task, 0)
        assert listed[task.task_id] == session.split_variations("test")[:1], task.task_id
