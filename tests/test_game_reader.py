"""The robot's reading of the game's texts (game/reader.py): the benchmark's opening read back into the episode's
Observation, what stays hidden, the results of every action, and the reader's grammar errors."""
from __future__ import annotations

import random

import pytest

from conftest import dev_files, needs_dev
from symbolic_fiser.agents.registry import get
from symbolic_fiser.episode import load_episode
from symbolic_fiser.game import GameEnv, TextError, TextReader
from symbolic_fiser.game.reader import clean


def _read_opening(env: GameEnv) -> TextReader:
    ob, info = env.reset()
    r = TextReader()
    r.read_opening(ob)
    r.read_look(info["look"])
    r.read_inventory(info["inv"])
    return r


def _hidden_on_floor(world) -> set[str]:
    """What the fully observable opening cannot show: the contents of closed receptacles on the floor, where the
    robot stands (the benchmark prints the robot's own location the partially observable way)."""
    closed = {o.name for o in world if o.container == "floor" and o.is_receptacle and o.states.get("open") is False}
    return {o.name for o in world if o.container in closed}


@needs_dev
def test_fully_observable_opening_is_the_file_observation_but_the_floors_closed_receptacles():
    listed = []
    for f in dev_files():
        ep = load_episode(f)
        r = _read_opening(GameEnv(f, fully=True))
        obs, file_obs = r.observation(ep.id), ep.observation
        assert obs.actions == file_obs.actions, f.name
        assert obs.sentence == clean(file_obs.sentence), f.name  # the game drops commas
        hidden = _hidden_on_floor(file_obs.world)
        assert set(obs.world.objects) == set(file_obs.world.objects) - hidden, f.name
        for o in obs.world:
            assert o == file_obs.world[o.name], (f.name, o.name)
        assert (obs.world.human_at, obs.world.human_holding) == (file_obs.world.human_at, None)
        closed = {file_obs.world[n].container for n in hidden}
        assert closed <= r.unseen and not closed & r.seen
        assert r.unseen == {o.name for o in file_obs.world if o.container == "floor" and o.is_receptacle
                            and o.states.get("open") is False}, f.name
        if hidden:
            listed.append(f.name)
    # 198 of the 668 dev episodes have something in a closed receptacle on the floor (docs/game.md)
    assert len(listed) == 198


@needs_dev
def test_partially_observable_opening_knows_the_floor_and_the_humans_sentences():
    for f in dev_files()[::7]:
        ep = load_episode(f)
        r = _read_opening(GameEnv(f, fully=False))
        obs, truth = r.observation(ep.id), ep.observation.world
        assert obs.actions == ep.observation.actions
        assert obs.world.locations == truth.locations  # every location of the room's list
        for o in obs.world:  # what it knows is true; states only where a look showed them
            t = truth[o.name]
            assert (o.cls, o.subclass, o.type, o.abilities) == (t.cls, t.subclass, t.type, t.abilities)
            assert (o.relation, o.container) == (t.relation, t.container), (f.name, o.name)
            if o.name not in r.unknown_states:
                assert o.states == t.states
            else:
                assert all(t.states[k] == v for k, v in o.states.items())
        on_floor = {o.name for o in truth if o.container == "floor"}
        assert on_floor <= set(obs.world.objects)
        assert "floor" in r.seen and "cabinet" not in r.seen
        named = {n for a in ep.observation.actions for n in a.objects}
        assert named <= set(obs.world.objects)


@needs_dev
def test_fiser_decides_from_the_texts_as_from_the_file():
    """Fully observable, at the start: on every dev episode the reader's Observation makes fiser hand over the
    same object with the same plan as the file's Observation (where the two observations are equal this holds
    by itself; the others, hidden floor contents and sentences with commas, are run)."""
    agent = get("fiser")
    run = differ = 0
    for f in dev_files():
        ep = load_episode(f)
        obs = _read_opening(GameEnv(f, fully=True)).observation(ep.id)
        file_obs = ep.observation
        if obs.world == file_obs.world and obs.sentence == file_obs.sentence:
            continue
        run += 1
        a, b = agent.act(obs), agent.act(file_obs)
        differ += (a.target, a.actions) != (b.target, b.actions)
    assert run >= 198 and differ == 0


@pytest.mark.parametrize("fully", [True, False])
@needs_dev
def test_reader_follows_random_play(fully):
    """Random valid actions (and looks, questions, nonsense): after every step the reader agrees with the game's
    own state on every object it knows, on where the robot stands and on what it holds."""
    rng = random.Random(11)
    extra = ["look", "inventory", "examine", "help", "fly to the moon", "pick up notebook",
             "question: which type do you mean", "question: where is the object you want"]
    for f in rng.sample(dev_files(), 12):
        env = GameEnv(f, fully=fully, step_limit=60)
        ob, info = env.reset()
        r = TextReader()
        r.read_opening(ob)
        r.read_look(info["look"])
        r.read_inventory(info["inv"])
        for _ in range(60):
            acts = [v for v in info["valid"] if not v.startswith("move")] if rng.random() < 0.7 else []
            a = rng.choice(acts or info["valid"]) if rng.random() < 0.85 else rng.choice(extra)
            ob, reward, done, info = env.step(a)
            r.read_result(a, ob)
            r.read_look(info["look"])
            r.read_inventory(info["inv"])
            world = r.observation().world
            unknown = r.unknown_states
            # the game's state (test only: the robot never reads it)
            for o in world:
                assert (o.relation, o.container) == (env.state.where(o.name) or (None, None)), (f.name, a, o.name)
                if o.name not in unknown:
                    assert o.states == env.state.shown[o.name], (f.name, a, o.name)
            assert r.robot_holding == env.state.holding
            assert r.robot_at == ("human" if env.state.at == "h" else env.state.at)
            if fully or r.robot_at == "human":
                assert sorted(r.human_holding) == sorted(env.state.human)
            if done:
                break


# -- the grammar, on small texts -----------------------------------------------------------------------------------
OPENING = ("Welcome to the world! In the room there is the human a table a cabinet. You cannot see whether the "
           "human agent has taken any actions towards the goal. Human stops and says 'Hand me the red box.' Now "
           "you are standing on the floor. You are at the floor. You see floor. On floor you can see red large "
           "closed box 0 green small open box 1 dusty notebook 0. In box 1 you can see notebook 1. You see table. On table you "
           "can see nothing. You see closed cabinet. In cabinet you can see red large closed box 2. In box 2 you "
           "can see apple 0. Human is currently holding nothing. Now it is your turn to help human to achieve the "
           "goal!")


def test_opening_grammar_and_what_is_seen():
    r = TextReader()
    r.read_opening(OPENING)
    obs = r.observation("x")
    w = obs.world
    assert obs.sentence == "Hand me the red box." and obs.actions == ()
    assert w.locations == ("floor", "table", "cabinet")
    assert w["box#0"].states == {"open": False, "dusty": False, "color": "red", "size": "large"}
    assert w["notebook#0"].states["dusty"] is True and w["notebook#0"].container == "floor"
    assert (w["notebook#1"].relation, w["notebook#1"].container) == ("inside", "box#1")
    assert (w["apple#0"].relation, w["apple#0"].container) == ("inside", "box#2")
    assert w["box#2"].states["size"] == "large" and w["cabinet"].states["open"] is False
    # the robot's own location the partial way: a closed box there is unseen; elsewhere (full way) seen
    assert r.seen == {"floor", "box#1", "table", "cabinet", "box#2"}
    assert r.unseen == {"box#0"}


def test_results_update_what_the_robot_knows():
    r = TextReader()
    r.read_opening(OPENING)
    r.read_result("open box 0", "You open the red box (box 0).")
    assert r.observation().world["box#0"].states["open"] is True
    r.read_result("pick up notebook 1 from box 1", "You pick up the notebook (notebook 1) from the green box "
                                                    "(box 1) at the floor.")
    assert r.robot_holding == "notebook#1" and r.observation().world["notebook#1"].container is None
    r.read_result("move to table", "You move from the floor to the table.")
    r.read_result("put notebook 1 onto table", "You put the notebook (notebook 1) on the table.")
    assert r.robot_holding is None and r.observation().world["notebook#1"].container == "table"
    r.read_result("pick up notebook 1", "You pick up the notebook (notebook 1) from the table.")
    r.read_result("move to human", "You move from the table to the human.")
    assert r.robot_at == "human"
    r.read_result("give notebook 1 to human", "You give the notebook (notebook 1) to human. You reach the goal!")
    assert r.human_holding == ["notebook#1"] and r.goal_reached
    r.read_result("question: which type do you mean", "I mean the box.")
    assert r.answers[-1].answer == "I mean the box."
    for refused in ("I cannot understand.", "I can't understand what you mean!", "You are not able to do so."):
        r.read_result("open box 9", refused)
    r.read_inventory("You are holding  dusty notebook 0.\nRecall your task:\n...")
    assert r.robot_holding == "notebook#0"


def test_a_look_in_front_of_the_human():
    r = TextReader()
    r.read_opening(OPENING)
    r.read_look("\nYou are in front of the human who is currently holding the large red box (box 2) the apple.\n")
    assert r.robot_at == "human" and r.human_holding == ["box#2", "apple#0"]


@pytest.mark.parametrize("text", [
    OPENING.replace("closed box 0", "closed box"),  # no index
    OPENING.replace("red large closed box 0", "red closed box 0"),  # a box is printed with its size
    OPENING.replace("dusty notebook 0", "fuzzy notebook 0"),  # not a state word
    OPENING.replace("dusty notebook 0", "dusty gizmo 0"),  # not a type
    OPENING.replace("In box 1 you can see", "In box 7 you can see"),  # not listed there
    OPENING.replace("Welcome to the world!", "Hello!"),
])
def test_texts_off_the_grammar_are_errors_naming_the_sentence(text):
    with pytest.raises(TextError) as e:
        TextReader().read_opening(text)
    assert e.value.sentence


def test_unknown_result_text_is_an_error():
    r = TextReader()
    r.read_opening(OPENING)
    with pytest.raises(TextError, match="not a result text"):
        r.read_result("dance", "You dance a little.")
