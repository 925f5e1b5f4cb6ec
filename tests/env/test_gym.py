"""The Gymnasium env on the real simulator: the checker, the gold path, limits, the vector form."""

import json
import warnings

import gymnasium
import pytest
from gymnasium.utils.env_checker import check_env

from swiftsage.env.gym import ENV_ID, EpisodeOver, ScienceWorldEnv, ScienceWorldVectorEnv
from swiftsage.errors import ConfigError
from swiftsage.evaluate.play.records import RunRecords, StepLog
from swiftsage.tasks import UnknownTaskError

# a text env has no frame rate; the checker asks for one whatever the render mode
NO_FPS = "ignore:.*render fps"


@pytest.fixture
def env(session):
    """A 4-2 world on the shared session's JVM, 30 steps, test split."""
    with ScienceWorldEnv("4-2", split="test", step_limit=30, render_mode="ansi",
                         host=session) as world:  # fmt: skip
        yield world


def test_the_env_is_registered_and_bad_settings_fail_before_a_jvm_starts():
    assert ENV_ID in gymnasium.registry
    with pytest.raises(UnknownTaskError, match="unknown task '9-9'; valid task ids"):
        ScienceWorldEnv("9-9")
    with pytest.raises(ConfigError, match="a variation or a split index, not both"):
        ScienceWorldEnv("4-2", 3, index=0)
    with pytest.raises(ConfigError, match="unknown split 'holdout'"):
        ScienceWorldEnv("4-2", split="holdout")
    with pytest.raises(ConfigError, match="step_limit must be ≥ 1"):
        ScienceWorldEnv("4-2", step_limit=0)


@pytest.mark.filterwarnings(NO_FPS)
def test_gymnasiums_env_checker_passes(env):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any other complaint fails the test
        warnings.filterwarnings("ignore", ".*render fps")
        warnings.filterwarnings("ignore", ".*alternative render modes")  # no spec: made directly
        check_env(env)


def test_reset_picks_a_split_variation_by_seed_and_info_has_both_validity_tests(env):
    first, info = env.reset(seed=7)
    again, info_again = env.reset(seed=7)
    assert first == again and info["variation"] == info_again["variation"]
    assert info["variation"] in env.variations and first == env.render()
    assert {"score", "moves", "look", "inventory", "valid", "is_valid"} <= set(info)
    is_valid = info["is_valid"]
    listed = info["valid"][0]
    assert is_valid(listed) and is_valid(listed, "listed")
    assert is_valid(listed.upper()) and not is_valid(listed.upper(), "listed")
    assert not is_valid("eat the moon") and not is_valid("eat the moon", "listed")


def test_bad_variations_and_a_step_after_the_end_get_clear_errors(session, env):
    with pytest.raises(ConfigError, match=r"4-2 has \d+ test variations: index 10000 is out"):
        ScienceWorldEnv("4-2", split="test", index=10_000, host=session)
    with pytest.raises(ConfigError, match=r"4-2 has variations 0\.\.\d+: 99999 does not exist"):
        env.reset(options={"variation": 99_999})
    with pytest.raises(EpisodeOver, match="call reset"):
        env.step("look around")  # never reset
    short = ScienceWorldEnv("4-2", 0, step_limit=2, valid_actions=False, host=session)
    short.reset()
    assert short.step("look around")[2:4] == (False, False)
    assert short.step("look around")[2:4] == (False, True)  # truncated at the limit
    with pytest.raises(EpisodeOver, match="the episode is over"):
        short.step("look around")


@pytest.mark.integration
def test_the_gold_path_through_gym_reproduces_the_runners_oracle_episode(session, oracle_test_run):
    (record,) = RunRecords(oracle_test_run.folder).finished().values()
    env = ScienceWorldEnv(record.task_id, record.variation, simplifications="easy", step_limit=30,
                          valid_actions=False, host=session)  # fmt: skip
    _, info = env.reset(options={"gold_path": True})
    steps = []
    for action in info["gold_actions"]:
        observation, reward, terminated, truncated, step_info = env.step(action)
        step = step_info["step"]
        ambiguity = {} if step.ambiguity is None else {
            "ambiguity": step.ambiguity, "ambiguity_choice": step.ambiguity_choice
        }  # fmt: skip
        steps.append(StepLog(action, action, observation, step_info["score"], int(reward),
                             "oracle", info=ambiguity).to_dict())  # fmt: skip
        if terminated or truncated:
            break
    assert terminated and step_info["score"] == 100
    ours = json.dumps(steps, ensure_ascii=False)
    assert ours == json.dumps([s.to_dict() for s in record.steps], ensure_ascii=False)


def test_the_vector_env_plays_several_worlds_on_one_jvm(session):
    vector = ScienceWorldVectorEnv(3, task="4-2", split="test", step_limit=2,
                                   valid_actions=False, host=session)  # fmt: skip
    observations, infos = vector.reset(seed=3)
    assert len(observations) == 3 and list(infos["variation"]) == [
        ScienceWorldEnv("4-2", split="test", host=session).reset(seed=3 + i)[1]["variation"]
        for i in range(3)
    ]
    for _ in range(2):
        observations, rewards, terminated, truncated, infos = vector.step(["look around"] * 3)
    assert list(truncated) == [True] * 3 and not any(terminated)
    again, rewards, *_, infos = vector.step(["look around"] * 3)  # next-step autoreset
    assert list(infos["moves"]) == [0, 0, 0] and list(rewards) == [0.0] * 3
    assert list(again) == list(infos["look"])  # each world's first room, a new variation
    vector.close()
