"""The game as a Gymnasium environment (symbolic_fiser.game.gym_env; optional extra `game`)."""
import json
import warnings

import pytest

gymnasium = pytest.importorskip("gymnasium")

from symbolic_fiser.game.gym_env import ENV_ID, HandMeThatEnv  # noqa: E402

from test_game_env import small_episode  # noqa: E402


@pytest.fixture
def episode_file(tmp_path):
    p = tmp_path / "episode.json"
    p.write_text(json.dumps(small_episode()))
    return p


def test_env_checker_passes(episode_file):
    from gymnasium.utils.env_checker import check_env
    for fully in (True, False):
        env = gymnasium.make(f"symbolic_fiser.game.gym_env:{ENV_ID}", episodes=str(episode_file), fully=fully)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # advice (e.g. on wrappers), not failures
            check_env(env.unwrapped)


def test_text_observations_and_the_same_info(episode_file):
    env = HandMeThatEnv([episode_file], step_limit=3)
    ob, info = env.reset(seed=1)
    assert ob.startswith("Welcome to the world!") and env.observation_space.contains(ob)
    assert set(info) == {"look", "inv", "valid", "score", "moves", "question_cost"}
    ob, reward, terminated, truncated, info = env.step("move to table")
    assert (ob, reward, terminated, truncated) == ("You move from the floor to the table.", -1.0, False, False)
    env.step("look")
    ob, reward, terminated, truncated, info = env.step("look")
    assert (terminated, truncated) == (False, True)  # the step limit
    env.reset(options={"episode": str(episode_file)})
    assert env.step("stop")[2:4] == (True, False)
