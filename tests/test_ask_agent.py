"""fiser-ask playing the game (GameEnv) on real dev episodes: it retries after a wrong hand-over, asks when one
try is all the steps allow, and its ablation never asks."""
import pytest

from symbolic_fiser.agents.registry import get
from symbolic_fiser.episode import load_episode
from symbolic_fiser.game import GameEnv
from symbolic_fiser.game.answers import is_question

from conftest import dev_files, needs_dev


def play(agent, path, step_limit=40):
    """Play `agent` in GameEnv, giving it the file's observation (what the text reader reproduces fully
    observable). Returns (turns [(action, ob, reward, why)], final info)."""
    env = GameEnv(path, fully=True, step_limit=step_limit)
    ob, info = env.reset()
    agent.step_limit = step_limit
    agent.start(load_episode(path).observation)
    turns, done = [], False
    while not done:
        move = agent.next_action()
        ob, reward, done, info = env.step(move.action)
        agent.observe(move.action, ob, reward, done, info["look"], info["inv"])
        turns.append((move.action, ob, reward, move.why))
    return turns, info


def level(path):
    return load_episode(path).truth.level


@pytest.fixture(scope="module")
def level3():
    return [f for f in dev_files() if "-3.json" in f.name][:80]


@needs_dev
def test_retries_after_a_wrong_hand_over(level3):
    for path in level3:
        agent = get("fiser-ask-never")
        turns, info = play(agent, path)
        gives = [t for t in turns if t[0].startswith("give ")]
        if len(gives) >= 2:
            break
    else:
        pytest.skip("no level-3 episode among the first 80 needs a second try")
    assert "You reach the goal!" in turns[-1][1] and turns[-1][0].startswith("give ")
    assert all("You reach the goal!" not in t[1] for t in gives[:-1])
    assert info["score"] == 100 - info["moves"]
    # each wrong object left the belief: no meaning that holds it keeps mass
    names = agent.belief.table.names
    probs = agent.belief.object_probs()
    for action, *_ in gives[:-1]:
        assert agent.belief.wrong and all(probs[names.index(o)] == 0 for o in agent.belief.wrong)
    assert not any(is_question(t[0]) for t in turns)


@needs_dev
def test_asks_when_one_try_is_all_the_steps_allow(level3):
    from symbolic_fiser.agents.asking.value import evaluate
    import numpy as np
    for path in level3:
        agent = get("fiser-ask")
        agent.start(load_episode(path).observation)
        first, nxt = agent.lengths()
        p = agent.belief.object_probs()
        reach = first[(p > 0) & np.isfinite(first)]
        if not 0.3 < p.max() < 0.8 or len(reach) == 0:
            continue
        limit = int(reach.max()) + 1  # a question and any one hand-over fit ...
        if limit >= first.min() + nxt.min():  # ... and two hand-overs do not
            continue
        if evaluate(agent.belief, first, nxt, limit).choice is not None:
            break
    else:
        pytest.skip("no unsure level-3 episode among the first 80 where a question pays")
    turns, info = play(get("fiser-ask"), path, step_limit=limit)
    action, ob, reward, why = turns[0]
    assert is_question(action) and reward in (-10, -30)
    assert why["chose"] == "ask" and why["questions"][action] > why["act"]
    assert not is_question(turns[1][0]) and turns[1][3]["chose"] == "act"  # then it hands over
    never, _ = play(get("fiser-ask-never"), path, step_limit=limit)
    assert not any(is_question(t[0]) for t in never)


@needs_dev
def test_sure_episodes_are_played_as_one_hand_over():
    path = next(f for f in dev_files() if f.name == "task-bring_me-2-0-2.json")
    turns, info = play(get("fiser-ask"), path)
    assert [t[0] for t in turns] == ["move to bed", "pick up notebook 0", "move to human", "give notebook 0 to human"]
    assert info["score"] == 96
    why = turns[0][3]
    assert why["chose"] == "act" and why["target"] == "notebook#0" and why["act"] == pytest.approx(96, abs=0.01)


@needs_dev
def test_one_shot_act_is_the_first_hand_over():
    path = next(f for f in dev_files() if f.name == "task-bring_me-2-0-2.json")
    d = get("fiser-ask").act(load_episode(path).observation)
    assert d.actions == ["move to bed", "pick up notebook 0", "move to human", "give notebook 0 to human"]


@needs_dev
def test_objects_seen_later_join_the_belief():
    # the meant wreath lies in a closed package on the floor, where the robot starts: the opening's look does not
    # show it; after the robot has moved, the look does, and the robot hears the sentence again with it
    from symbolic_fiser.game.play import play as play_game
    path = next(f for f in dev_files() if f.name == "task-bring_me-57-10007-3.json")
    agent = get("fiser-ask")
    dialogue = play_game(agent, GameEnv(path, fully=True, step_limit=40))
    assert agent.refreshed > 0
    assert dialogue.success and dialogue.turns[-1].action == "give wreath to human"


def test_looks_before_giving_up_when_the_sentence_names_an_unseen_receptacle():
    # a generated episode (seed 9191, episode 4586): "Hand me the thing in the small green package (package 0)",
    # a closed package on the floor where the robot starts, whose contents the opening's look does not show;
    # nothing it has seen fits, so it moves (the look then shows the floor's receptacles) and hands over
    from symbolic_fiser.game.play import play as play_game
    from symbolic_fiser.generation.pipeline import Generator, generate_episode
    raw = generate_episode(Generator.load(), 9191, 4586)
    assert "package (package 0)" in raw["task_description"]
    dialogue = play_game(get("fiser-ask"), GameEnv(None, fully=True, step_limit=40, raw=raw))
    assert dialogue.turns[0].action == "move to human" and dialogue.turns[0].why["chose"] == "look"
    assert dialogue.success and dialogue.turns[-1].action == "give hardback 0 to human"
    # partially observable the robot searches (fiser-explore's rule): the closed package where it stands is the
    # likeliest place of a meant thing it has not seen, so it opens it first
    dialogue = play_game(get("fiser-ask"), GameEnv(None, fully=False, step_limit=40, raw=raw))
    assert [t.action for t in dialogue.turns] == ["open package 0", "pick up hardback 0 from package 0",
                                                  "move to human", "give hardback 0 to human"]


def test_falls_back_when_every_meaning_held_possible_is_out_of_reach():
    # a generated episode (seed 9393, episode 1200): "Bring me that." The listener holds the open box likely, then
    # what lies in it, then the notebooks; the box goes first (with its contents, out of reach in the human's
    # hands), then notebook 0; the meant notebook 1 (not dusty) is no meaning the listener held possible. With
    # nothing left in reach it falls back to every meaning of the scene, asks, and hands over notebook 1.
    from symbolic_fiser.game.play import play as play_game
    from symbolic_fiser.generation.pipeline import Generator, generate_episode
    raw = generate_episode(Generator.load(), 9393, 1200)
    agent = get("fiser-ask")
    dialogue = play_game(agent, GameEnv(None, fully=True, step_limit=40, raw=raw))
    gives = [t.action for t in dialogue.turns if t.action.startswith("give ")]
    assert gives[:2] == ["give box 1 to human", "give notebook 0 to human"]
    assert dialogue.success and gives[-1] == "give notebook 1 to human"
    assert agent.belief.fallback and dialogue.questions >= 1
