"""The fast paths give what the plain ones give (on the package's own generated demo episodes)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from symbolic_fiser import logic
from symbolic_fiser.episode import load_episode
from symbolic_fiser.generation.relaxed import TracedOrder, location_order
from symbolic_fiser.generation.useful import usefulness
from symbolic_fiser.inference.likelihood import ModelConfig, Trajectory, loglik_matrix, loglik_matrix_fast
from symbolic_fiser.inference.rewards import generator_rewards, order_sensitive
from symbolic_fiser.planning.cost import CostModel

DEMO = Path(__file__).resolve().parent.parent / "symbolic_fiser" / "demo" / "generated"


@pytest.fixture(scope="module")
def demo():
    domain = logic.load_domain()
    eps = [load_episode(f) for f in sorted(DEMO.glob("*.json"))]
    assert eps
    return [(ep, logic.ground_all(domain, ep.observation.world)) for ep in eps]


def test_fast_likelihood_equals_the_goal_by_goal_reference(demo):
    cfg = ModelConfig()
    for ep, goals in demo:
        a = loglik_matrix(goals, Trajectory(ep.observation), cfg)
        b = loglik_matrix_fast(goals, Trajectory(ep.observation), cfg)
        assert a.shape == b.shape == (len(ep.observation.actions), len(goals))
        assert np.allclose(a, b, rtol=0, atol=1e-12), ep.path


def _every_order_scored(world, initial, subgoals, remaining, samples, seed=0):
    """generator_rewards without reusing an earlier order's table."""
    rng = np.random.default_rng(seed)
    tables: dict = {}
    for _ in range(samples):
        r = usefulness(world, subgoals, remaining, location_order(initial, subgoals, rng)).useful_rewards()
        key = tuple(sorted(r.items()))
        tables.setdefault(key, [0.0, r])[0] += 1.0 / samples
    return [(w, r) for w, r in tables.values()]


def test_reusing_an_agreeing_orders_table_changes_no_reward(demo):
    checked = 0
    for ep, goals in demo:
        world, initial = ep.observation.world, ep.observation.initial_world
        model = CostModel(world)
        sensitive = [g for g in goals if order_sensitive(world, g.subgoals)][::7][:6]
        for g in sensitive:
            rem = model.plan_cost(g)
            got = generator_rewards(world, initial, g.subgoals, rem, samples=8)
            want = _every_order_scored(world, initial, g.subgoals, rem, 8)
            assert [(pytest.approx(w), r) for w, r in want] == list(got.components)
            checked += 1
    assert checked >= 20


def test_traced_order_records_its_answers_and_checks_them_on_another_order():
    t = TracedOrder({"bed": 0, "sofa": 1, "box#0": 0, "box#1": 1})
    assert t.first(["box#1", "box#0"]) == "box#0"
    assert t.first_of(["sofa", "bed"]) == "bed"
    assert t.agrees({"sofa": 2, "bed": 0, "box#0": 1, "box#1": 2})  # same answers, other ranks
    assert not t.agrees({"bed": 1, "sofa": 0, "box#0": 0, "box#1": 1})  # another first location
    assert not t.agrees({"bed": 0, "sofa": 1, "box#0": 1, "box#1": 0})  # another first box
    assert not t.agrees({"bed": 0, "sofa": 1, "box#0": 0})  # other names
    # a question never asked does not matter
    assert TracedOrder({"bed": 0, "sofa": 1}).agrees({"bed": 1, "sofa": 0})


def test_incremental_subgoal_facts_equal_fresh_cost_models(demo):
    from symbolic_fiser.inference.likelihood import GoalIndex, SubgoalStates
    for ep, goals in demo:
        traj = Trajectory(ep.observation)
        idx = GoalIndex(goals)
        states = SubgoalStates(traj, idx)
        for k in reversed(range(traj.n + 1)):  # out of order on purpose: built on demand
            fresh = CostModel(traj.states[k])
            assert states.costs(k) == [fresh.subgoal(s) for s in idx.subgoals]
            assert states.sat(k).tolist() == [fresh.subgoal(s).satisfied for s in idx.subgoals]
            assert all(traj.models[k].fetch(o.name) == fresh.fetch(o.name) for o in traj.states[k])
            assert all(traj.models[k].access(o.name) == fresh.access(o.name) for o in traj.states[k]
                       if o.child_relation is not None)


def test_handover_memo_changes_no_usefulness(demo):
    from symbolic_fiser.generation.relaxed import HandoverMemo
    checked = 0
    for ep, goals in demo:
        world, initial = ep.observation.world, ep.observation.initial_world
        memo = HandoverMemo(world)  # shared by all goals and orders of this world, as the posterior shares it
        rng = np.random.default_rng(1)
        for g in goals[::5][:40]:
            order = location_order(initial, g.subgoals, rng) if checked % 2 else None
            plain = usefulness(world, g.subgoals, 9, order)
            fast = usefulness(world, g.subgoals, 9, order, memo)
            assert plain == fast, g.key
            checked += 1
    assert checked >= 200
    with pytest.raises(ValueError, match="another world"):
        usefulness(demo[0][0].observation.world, demo[0][1][0].subgoals, 9, None, HandoverMemo(demo[1][0].observation.world))


def test_ground_all_shares_equal_subgoals_and_grounds_as_each_template_alone(demo):
    domain = logic.load_domain()
    for ep, goals in demo[:4]:
        world = ep.observation.world
        alone = [g for t in domain.templates for g in logic.grounding.ground(t, world, domain)]
        assert goals == alone
        assert [(g.key, g.slot_values) for g in goals] == [(g.key, g.slot_values) for g in alone]
        by_value: dict = {}
        for g in goals:
            for s in g.subgoals:
                assert by_value.setdefault(s, s) is s  # one object per distinct sub-goal
