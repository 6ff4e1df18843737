"""Plan recognition and the listener over the scene belief (belief/listener.py): a point-mass belief gives the
fully observable result and decision; otherwise probabilities stay probabilities and seen places hold no unseen
mass."""
import numpy as np
import pytest

from symbolic_fiser.agents.registry import get
from symbolic_fiser.belief import SceneBelief, listen_over_belief, partial_view
from symbolic_fiser.episode import Observation, episode_from_dict
from symbolic_fiser.generation.pipeline import Generator, generate_episode
from symbolic_fiser.language import listen_observation


@pytest.fixture(scope="module")
def episodes():
    gen = Generator.load()
    return [episode_from_dict(generate_episode(gen, 808, i), episode_id=f"g{i}") for i in range(5)]


@pytest.fixture(scope="module")
def fiser():
    return get("fiser")


def _all_seen(world):
    """Every place visited and every closed thing opened; the world handed to the belief shows them closed again
    (the robot knows what it opened itself: the world as the human left it)."""
    opened = [o.name for o in world if o.openable and not o.is_open and (o.is_location or o.is_receptacle)]
    ws, seen = partial_view(world, list(world.locations), opened)
    return ws.with_objects(ws[n].with_state("open", False) for n in opened), seen


def test_everything_seen_gives_the_fully_observable_decision(episodes, fiser):
    for ep in episodes:
        o = ep.observation
        ws, seen = _all_seen(o.world)
        belief = SceneBelief.from_view(ws, seen, o.actions)
        assert belief.is_certain()
        view = Observation(o.episode_id, ws, o.actions, o.sentence)
        bl = listen_over_belief(fiser, view, belief, 8, np.random.default_rng(1))
        assert bl.certain and len(bl.worlds) == 1 and bl.worlds[0] == o.world
        mixture, _, _, serving = fiser.context(o, None)
        full = listen_observation(o, mixture, speakers="per-goal", max_goals=32, serving=serving)
        for name, score in zip(full.names, full.pragmatic):
            assert abs(bl.p(name) - float(score)) < 1e-12, name
        decided = fiser.act(Observation(o.episode_id, bl.worlds[0], o.actions, o.sentence))
        reference = fiser.act(o)
        assert (decided.target, decided.actions) == (reference.target, reference.actions)


def test_a_partial_view_spreads_the_meant_object_over_unseen_places(episodes, fiser):
    ep = episodes[0]
    o = ep.observation
    ws, seen = partial_view(o.world)  # the floor only
    belief = SceneBelief.from_view(ws, seen, o.actions)
    assert not belief.is_certain()
    view = Observation(o.episode_id, ws, o.actions, o.sentence)
    bl = listen_over_belief(fiser, view, belief, 6, np.random.default_rng(2))
    assert len(bl.worlds) == 6 and abs(bl.weights.sum() - 1) < 1e-12 and bl.ess >= 1.0
    assert np.all((bl.p_success >= 0) & (bl.p_success <= 1 + 1e-12))
    assert np.all(bl.p_unseen_at <= bl.p_at + 1e-12) and bl.p_at.max() <= 1 + 1e-12
    floor = bl.locations.index("floor")
    assert bl.p_unseen_at[floor] == 0.0  # the floor was seen (its closed receptacles aside: none is unseen mass
    # unless a closed receptacle stands there)
    closed_on_floor = [n for n in o.world.contents("floor") if o.world[n].openable and not o.world[n].is_open]
    if not closed_on_floor:
        assert bl.p_unseen_at[floor] == 0.0
    equal = listen_over_belief(fiser, view, belief, 6, np.random.default_rng(2), weigh="equal")
    assert np.allclose(equal.weights, 1 / 6)
    with pytest.raises(ValueError, match="weigh"):
        listen_over_belief(fiser, view, belief, 2, weigh="bogus")


def test_what_a_wrong_handover_rules_out_gets_no_mass(episodes, fiser):
    for ep in episodes[:3]:
        o = ep.observation
        ws, seen = partial_view(o.world, [loc for loc in o.world.locations][:8])
        belief = SceneBelief.from_view(ws, seen, o.actions)
        view = Observation(o.episode_id, ws, o.actions, o.sentence)
        first = listen_over_belief(fiser, view, belief, 4, np.random.default_rng(3))
        ranked = first.ranked_known()
        if not ranked:
            continue
        x = ranked[0][0]
        after = listen_over_belief(fiser, view, belief, 4, np.random.default_rng(3), excluded=[x])
        assert after.p(x) == 0.0
        assert len(after.worlds) == 0 or abs(after.weights.sum() - 1) < 1e-12
        for w, res in zip(after.worlds, after.results):  # every kept world leaves something else to mean
            assert res.mode != "no-referent"
        assert after.draws >= len(after.worlds)
