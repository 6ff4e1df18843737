"""Plan recognition as an inverse of the generator's human: which object next, the generator's rewards, and the
agent's expected-success decision."""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from symbolic_fiser.agents import fiser as fiser_mod
from symbolic_fiser.generation import pipeline
from symbolic_fiser.generation.human_planner import plan_subgoal
from symbolic_fiser.generation.useful import usefulness
from symbolic_fiser.inference.likelihood import ModelConfig, _choose_next
from symbolic_fiser.inference.rewards import generator_rewards, order_sensitive
from symbolic_fiser.planning.cost import CostModel

from inference_helpers import allin, loc, scene, thing


def _books(closed_one: bool):
    objs = [loc("floor"), loc("table"), loc("shelf"), loc("cabinet", inside=True, open_=False),
            thing("book#0", "floor")]
    if closed_one:
        objs.append(thing("book#1", "cabinet", rel="inside"))
    else:
        objs += [thing("book#1", "shelf"), thing("book#2", "shelf")]
    return scene(*objs).with_human(at="table")


def _first_picks(world, sub, n=30):
    picks = []
    for seed in range(n):
        plan = plan_subgoal(world, sub, np.random.default_rng(seed))
        picks.append(next(a.target for a in plan if a.verb == "pick"))
    return picks


def test_next_object_follows_the_generators_search_lone_location_first():
    w = _books(closed_one=False)
    sub = allin("book", "table")
    picks = _first_picks(w, sub)
    assert picks.count("book#0") > 0.7 * len(picks)  # the generator's A* clears a location first
    m = CostModel(w)
    ff = _choose_next(m, m.subgoal(sub), "table", ModelConfig(choice="ff"))
    old = _choose_next(m, m.subgoal(sub), "table", ModelConfig(choice="fetch"))
    assert ff["book#0"] > 0.5 > old["book#0"]


def test_next_object_follows_the_generators_search_closed_container_first():
    w = _books(closed_one=True)
    sub = allin("book", "table")
    picks = _first_picks(w, sub)
    assert picks.count("book#1") > 0.7 * len(picks)  # opening the cabinet removes an open from h at once
    m = CostModel(w)
    ff = _choose_next(m, m.subgoal(sub), "table", ModelConfig(choice="ff"))
    old = _choose_next(m, m.subgoal(sub), "table", ModelConfig(choice="fetch"))
    assert ff["book#1"] > 0.5 and old["book#1"] < 0.5


def test_generator_rewards_reproduce_the_generators_tables(monkeypatch):
    seen = {}
    real = pipeline.usefulness

    def spy(cur, subgoals, left, order):
        u = real(cur, subgoals, left, order)
        seen["last"] = (cur, tuple(subgoals), u.useful_rewards())
        return u

    monkeypatch.setattr(pipeline, "usefulness", spy)
    gen = pipeline.Generator.load(None, goals=(26, 66, 25))
    hits = 0
    from symbolic_fiser.episode import episode_from_dict
    for i in range(6):
        ep = pipeline.generate_episode(gen, 5, i)
        cur, subs, table = seen["last"]
        w0 = episode_from_dict(ep, f"g{i}").observation.initial_world
        rem = CostModel(cur).plan_cost(SimpleNamespace(subgoals=subs))
        mix = generator_rewards(cur, w0, subs, rem)
        assert abs(sum(w for w, _ in mix.components) - 1) < 1e-9
        if not order_sensitive(cur, subs):  # goal 25: location targets, the order plays no part
            assert len(mix.components) == 1
            assert mix.components[0][1] == usefulness(cur, subs, rem, {}).useful_rewards()
        hits += any(r == table for _, r in mix.components)
    assert hits >= 5


def test_expected_success_prefers_the_object_that_beats_the_step_limit(monkeypatch):
    names = ("near", "far", "other")
    # meaning 0: {near, far} (0.6), meaning 1: {far} (0.4); far is in A(m) more often, but near is always
    # within the demo length when it is meant, far only when the demo went to far
    ext = np.array([[True, True, False], [False, True, False]])
    res = SimpleNamespace(names=names, pragmatic=np.array([0.6, 1.0, 0.0]), meaning_weights=np.array([0.6, 0.4]),
                          extension=ext)
    monkeypatch.setattr(fiser_mod, "plan_lengths", lambda world, c: {"near": 4, "far": 5, "other": 4})
    pick, why = fiser_mod.choose_expected(res, None)
    # E(near) = 0.6 · 1; E(far) = 0.6 · 1/2 + 0.4 · 1 = 0.7
    assert pick == "far" and why["rule"] == "expected-success"
    res.meaning_weights = np.array([0.8, 0.2])  # E(near) = 0.8, E(far) = 0.6
    assert fiser_mod.choose_expected(res, None)[0] == "near"


def test_listener_masks_meanings_whose_first_object_serves_no_subgoal():
    from language_world import kitchen
    from symbolic_fiser.language import listen
    w = kitchen()
    goals = [(0.5, {"book#0": -2.0, "book#1": -2.0}), (0.5, {"apple#0": -2.0})]
    plain = listen("Give me that.", w, goals, speakers="per-goal")
    masked = listen("Give me that.", w, goals, speakers="per-goal", serving=[{"book#0", "book#1"}, set()])
    i_apple = plain.names.index("apple#0")
    assert plain.pragmatic[i_apple] > 0 and masked.pragmatic[i_apple] == 0
    assert masked.goal_posterior[1] == 0 and np.isclose(masked.goal_posterior[0], 1)
    # a sentence only unserved meanings fit: the listener falls back to the literal reading, not to nothing
    one = [(1.0, {"book#0": -2.0, "book#1": -3.0})]
    fb = listen("Give me the clean one.", w, one, speakers="per-goal", serving=[{"book#0"}])
    assert fb.best() == "book#1"


def test_serving_objects_are_what_the_unfinished_subgoals_need():
    w = scene(loc("floor"), loc("table"), thing("book#0", "table"), thing("book#1", "floor"),
              thing("cup#0", "floor"), thing("pen#0", "floor")).with_human(at="floor")
    g = SimpleNamespace(subgoals=(allin("book", "table"), allin("cup", "table")))
    assert fiser_mod.serving_objects(CostModel(w), g) == {"book#1", "cup#0"}


def test_moved_worlds_share_a_correct_type_index():
    w = scene(loc("floor"), loc("table"), thing("book#0", "table"), thing("book#1", "floor"))
    assert w.of_type("book") == ["book#0", "book#1"]  # builds the index
    moved = w.with_object(w["book#0"].placed(None, None)).with_human(at="floor", holding="book#0")
    assert moved.__dict__.get("_by_type") is w.__dict__["_by_type"]
    assert moved.of_type("book") == ["book#0", "book#1"] and moved["book#0"].container is None
    from symbolic_fiser.world import Obj
    renamed = w.with_object(Obj("book#1", "THING", "misc", "pen", (), relation="ontop", container="floor",
                                states={}))
    assert "_by_type" not in renamed.__dict__ and renamed.of_type("pen") == ["book#1"]
