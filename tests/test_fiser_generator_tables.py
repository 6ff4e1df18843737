"""fiser's reward tables come from the generator's scoring of each kept goal's template (`goal_tables`), the same
source as goal-oracle's; `fiser-relaxed-tables` keeps the tables before (relaxed cost, world-order h_FF)."""
from types import SimpleNamespace

import numpy as np

from symbolic_fiser.agents import registry
from symbolic_fiser.agents.fiser import (FEW_ORDERS_BELOW, TABLE_BRANCH, FiserAgent, GoalHypothesis, GoalOracleAgent,
                                         generator_components, goal_serving, goal_tables, serving_objects)
from symbolic_fiser.inference.pair_rewards import benchmark_pairs, table_mixture
from symbolic_fiser.logic import load_domain
from symbolic_fiser.logic.subgoal import Subgoal
from symbolic_fiser.planning.cost import CostModel

from gen_worlds import books_world

FULL = load_domain().goal_space("full")
SOME_BOX = Subgoal("forall", "book", "inside", None, "box")
V2, NEW = 2, 37  # a v2 template (relaxed cost) and one outside v2 (h_FF)


def _posterior(goals, probs):
    w = books_world()
    calls = []

    def reward_mixture(goal, samples=8, evidence=True):
        calls.append((goal.template_id, samples, evidence))
        return SimpleNamespace(components=((1.0, {"book#2": -3.0}),))
    return SimpleNamespace(model=CostModel(w), initial_world=w, trajectory=None, goals=goals,
                           probs=np.asarray(probs, dtype=np.float64), reward_mixture=reward_mixture,
                           config=SimpleNamespace(order_evidence=False)), calls


def test_goal_tables_are_goal_oracles_tables():
    v2, new = GoalHypothesis((SOME_BOX,), template_id=V2), GoalHypothesis((SOME_BOX,), template_id=NEW)
    post, _ = _posterior([v2, new], [0.5, 0.5])
    oracle = GoalOracleAgent(goal_space="full")
    for goal in (v2, new):
        for kind in ("bring_me", "move_to"):
            ff = goal.template_id == NEW
            assert oracle.tables(post, goal, kind) == goal_tables(post, goal, kind, ff, oracle.table_samples)
        assert oracle.serving(post, goal) == goal_serving(post, goal, goal.template_id == NEW)


def test_fiser_scores_a_new_template_over_operator_orders_without_the_mask():
    w = books_world()
    v2, new = GoalHypothesis((SOME_BOX,), template_id=V2), GoalHypothesis((SOME_BOX,), template_id=NEW)
    post, calls = _posterior([v2, new], [0.25, 0.75])
    mixture, owner, serving = generator_components(post, [1, 0], "move_to", FULL)
    ff = table_mixture("move_to", w, w, [SOME_BOX], int(post.model.plan_cost(new)), ff=True, branch=TABLE_BRANCH)
    loc = table_mixture("move_to", w, w, [SOME_BOX], int(post.model.plan_cost(v2)), ff=False)
    assert [t for _, t in mixture] == [t for _, t in ff] + [t for _, t in loc]
    assert np.allclose([x for x, _ in mixture], [0.75 * x for x, _ in ff] + [0.25 * x for x, _ in loc])
    assert owner == [0] * len(ff) + [1] * len(loc)
    # no mask on the new template's components; the v2 template's keep `serving_objects`
    assert serving == [None] * len(ff) + [serving_objects(post.model, v2)] * len(loc)
    # the world-order h_FF table (the one before) is one of the new template's orders
    assert benchmark_pairs(w, [SOME_BOX], "move_to", int(post.model.plan_cost(new))).rewards in [t for _, t in ff]


def test_fiser_keeps_the_relaxed_hand_over_tables_on_v2_templates():
    v2a, v2b = GoalHypothesis((SOME_BOX,), template_id=V2), GoalHypothesis((SOME_BOX,), template_id=V2)
    light = FEW_ORDERS_BELOW / 2
    post, calls = _posterior([v2a, v2b], [1 - light, light])
    mixture, owner, serving = generator_components(post, [0, 1], "bring_me", FULL)
    assert [t for _, t in mixture] == [{("book#2", None): -3.0}] * 2 and owner == [0, 1]
    # heavy goals: the default orders and evidence; light ones 2 orders, no evidence (as `context_components`)
    assert calls == [(V2, 8, True), (V2, 2, False)]
    assert serving == [serving_objects(post.model, v2a)] * 2
    assert generator_components(post, [0, 1], "bring_me", FULL, mask=False)[2] is None


def test_fiser_uses_the_generator_tables_and_the_ablation_the_relaxed_ones():
    assert FiserAgent.tables_from == "generator"
    old = registry.get("fiser-relaxed-tables", goal_space="full")
    assert old.tables_from == "relaxed" and old.name == "fiser-relaxed-tables"


def test_light_goals_on_new_templates_get_fewer_operator_orders(monkeypatch):
    import symbolic_fiser.agents.fiser as fiser
    seen = []
    monkeypatch.setattr(fiser, "table_mixture", lambda kind, w, w0, subs, rem, ff, samples, **k:
                        seen.append((ff, samples)) or [(1.0, {("book#0", "box#0"): -1.0})])
    new_a, new_b = GoalHypothesis((SOME_BOX,), template_id=NEW), GoalHypothesis((SOME_BOX,), template_id=NEW)
    light = FEW_ORDERS_BELOW / 2
    post, _ = _posterior([new_a, new_b], [1 - light, light])
    generator_components(post, [0, 1], "move_to", FULL)
    assert seen == [(True, fiser.TABLE_SAMPLES), (True, fiser.LIGHT_FF_ORDERS)]


def test_the_tables_extract_the_earliest_alternative_and_the_variant_the_benchmarks_last_level_one(monkeypatch):
    import symbolic_fiser.agents.fiser as fiser
    assert fiser.TABLE_BRANCH == "earliest" and FiserAgent.table_branch == "earliest"
    assert GoalOracleAgent.table_branch == "earliest"
    old = registry.get("fiser-final-tables", goal_space="full")
    assert old.table_branch == "final" and old.tables_from == "generator"
    seen = []
    monkeypatch.setattr(fiser, "table_mixture", lambda kind, w, w0, subs, rem, ff, samples, **k:
                        seen.append(k["branch"]) or [(1.0, {("book#0", "box#0"): -1.0})])
    post, _ = _posterior([GoalHypothesis((SOME_BOX,), template_id=NEW)], [1.0])
    generator_components(post, [0], "move_to", FULL)
    generator_components(post, [0], "move_to", FULL, branch=old.table_branch)
    assert seen == ["earliest", "final"]


def test_the_two_branches_give_different_tables_on_a_scene_with_a_choice():
    # two boxes, books to box up: which box FF's relaxed plan uses decides the useful pairs under some orders
    w = books_world()
    rem = int(CostModel(w).plan_cost(GoalHypothesis((SOME_BOX,), template_id=NEW)))
    final = table_mixture("move_to", w, w, [SOME_BOX], rem, ff=True, branch="final")
    earliest = table_mixture("move_to", w, w, [SOME_BOX], rem, ff=True, branch="earliest")
    assert final and earliest and final != earliest
