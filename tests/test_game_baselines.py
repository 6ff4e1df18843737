"""The partially observable game's baselines (agents/game_baselines.py): they play through `game.play` from the
texts alone (never info['valid']), the sweep explores in the opening's order, opens what is closed, hands over what
the sentence fits of a type the human handled and goes on after a wrong hand-over; random-game is reproducible."""
import pytest

from symbolic_fiser.agents.registry import get
from symbolic_fiser.game import GameEnv
from symbolic_fiser.game.play import play
from symbolic_fiser.generation.pipeline import Generator, generate_episode

from conftest import DEV, needs_dev


class NoValid:
    """The game with `info['valid']` taken out: an agent that read it would fail here."""

    def __init__(self, env):
        self.env = env
        self.fully = env.fully
        self.path = env.path

    def _strip(self, info):
        return {k: v for k, v in info.items() if k != "valid"}

    def reset(self):
        ob, info = self.env.reset()
        return ob, self._strip(info)

    def step(self, action):
        ob, r, d, info = self.env.step(action)
        return ob, r, d, self._strip(info)


@pytest.fixture(scope="module")
def generated():
    gen = Generator.load()
    return [generate_episode(gen, 4040, i) for i in range(12)]


def test_the_baselines_play_without_the_valid_list(generated):
    for name in ("sweep", "random-game"):
        agent = get(name)
        for raw in generated[:4]:
            d = play(agent, NoValid(GameEnv(None, fully=False, raw=raw)))
            assert 1 <= d.moves <= 40
            assert d.agent == name


def test_sweep_visits_in_the_openings_order_and_opens_what_is_closed(generated):
    agent = get("sweep")
    raw = generated[0]
    env = GameEnv(None, fully=False, raw=raw, step_limit=200)
    d = play(agent, env)
    moves = [t.action[len("move to "):] for t in d.turns if t.action.startswith("move to ") and t.action != "move to human"]
    order = agent.reader.locations
    first = list(dict.fromkeys(moves))
    assert first == [loc for loc in order if loc in first]  # first visits follow the opening's order
    opened = [t.action for t in d.turns if t.action.startswith("open ")]
    assert len(opened) == len(set(opened))  # nothing opened twice
    for t in d.turns:
        if t.action.startswith("open "):
            assert t.ob.startswith("You open the ")


def test_sweep_goes_on_after_a_wrong_handover(generated):
    agent = get("sweep")
    wrong = 0
    for raw in generated:
        d = play(agent, GameEnv(None, fully=False, raw=raw, step_limit=200))
        for k, t in enumerate(d.turns):
            if t.action.startswith("give ") and t.ob.startswith("You give the ") and not t.done:
                wrong += 1
                assert k + 1 < len(d.turns)  # the game went on, and so did the sweep
        given = [t.action for t in d.turns if t.action.startswith("give ")]
        assert len(given) == len(set(given))  # never the same thing twice
    assert wrong >= 1


@needs_dev
def test_sweep_on_a_dev_episode():
    path = DEV / "task-bring_me-2-0-2.json"
    d = play(get("sweep"), GameEnv(path, fully=False))
    assert d.success and d.turns[-1].action == "give notebook 0 to human"
    assert [t.action for t in d.turns][:2] == ["open duffel_bag 1", "move to countertop"]


def test_random_game_is_reproducible_and_forms_only_seen_actions(generated):
    agent = get("random-game")
    raw = generated[1]
    a = [t.action for t in play(agent, GameEnv(None, fully=False, raw=raw)).turns]
    b = [t.action for t in play(agent, GameEnv(None, fully=False, raw=raw)).turns]
    assert a == b and len(a) == 40
    env = GameEnv(None, fully=False, raw=raw)
    ob, info = env.reset()
    agent.begin(ob, info["look"], info["inv"])
    for _ in range(25):
        options = agent.candidates()
        world = agent.world()
        for o in options:
            if o.startswith("open ") or o.startswith("pick up "):
                said = o.split(" from ")[0].replace("pick up ", "").replace("open ", "")
                t, _, k = said.partition(" ")
                assert (f"{t}#{k}" if k else t) in world  # only things it has seen
        move = agent.next_action()
        assert move.action in options
        ob, r, done, info = env.step(move.action)
        agent.observe(move.action, ob, r, done, info["look"], info["inv"])
        if done:
            break
