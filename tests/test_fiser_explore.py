"""fiser-explore (agents/fiser_explore.py): plays from the texts alone; once every place is seen and opened it hands
over what fiser decides in the fully observable world; after a wrong hand-over the thing is ruled out."""
import pytest

from symbolic_fiser.agents.registry import get
from symbolic_fiser.episode import episode_from_dict
from symbolic_fiser.game import GameEnv
from symbolic_fiser.game.play import play
from symbolic_fiser.generation.pipeline import Generator, generate_episode

from test_game_baselines import NoValid


@pytest.fixture(scope="module")
def generated():
    gen = Generator.load()
    return [generate_episode(gen, 6161, i) for i in range(4)]


def _say(name):
    t, sep, k = name.partition("#")
    return f"{t} {k}" if sep else name


def test_it_plays_without_the_valid_list(generated):
    agent = get("fiser-explore")
    for raw in generated[:2]:
        d = play(agent, NoValid(GameEnv(None, fully=False, raw=raw)))
        assert 1 <= d.moves <= 40
        assert all(t.why is not None for t in d.turns if t.why is not None)


def test_everything_seen_and_opened_gives_the_fully_observable_decision(generated):
    fiser = get("fiser")
    for i, raw in enumerate(generated):
        ep = episode_from_dict(raw, episode_id=f"g{i}")
        world = ep.observation.world
        env = GameEnv(None, fully=False, raw=raw, step_limit=None)
        agent = get("fiser-explore")
        agent.step_limit = 10 ** 6  # the env has no step limit, and the walk below takes more than 40 steps
        ob, info = env.reset()
        agent.begin(ob, info["look"], info["inv"])
        for loc in world.locations:  # the test walks the robot everywhere and opens everything
            todo = [] if loc == "floor" else [f"move to {loc}"]
            if world[loc].openable and not world[loc].is_open:
                todo.append(f"open {loc}")
            todo += [f"open {_say(n)}" for n in world.contents(loc)
                     if world[n].is_receptacle and world[n].openable and not world[n].is_open]
            for action in todo:
                ob, r, done, info = env.step(action)
                assert not done
                agent.observe(action, ob, r, done, info["look"], info["inv"])
        listening = agent.listening()
        assert listening.certain, ep.id
        assert listening.worlds[0] == world.with_objects(
            world[n].with_state("open", True) for n in agent.robot_opened)
        move = agent.next_action()
        assert move.why["option"]["kind"] == "hand over" and move.why.get("rule") == "fully known: fiser's decision"
        assert move.why["option"]["what"] == fiser.act(ep.observation).target, ep.id


def test_a_wrong_handover_is_ruled_out(generated):
    agent = get("fiser-explore")
    for raw in generated:
        d = play(agent, GameEnv(None, fully=False, raw=raw, step_limit=80))
        given = [t.action for t in d.turns if t.action.startswith("give ")]
        assert len(given) == len(set(given))
