"""Order evidence: the location order of the generator's relaxed-cost quirks weighted by the human's actions.

A tiny hand-made case: the goal is "all books inside some box", with one box on the table and one on the shelf,
both tied for the relaxed plan's "first branch" (so the order decides which box the human's heuristic aims at).
The human carries a book to the table's box: the order that ranks that box first explains it better."""
from __future__ import annotations

from itertools import permutations

from symbolic_fiser.generation.relaxed import TracedOrder, location_order
from symbolic_fiser.generation.useful import usefulness
from symbolic_fiser.inference import infer_goals
from symbolic_fiser.inference.likelihood import Trajectory
from symbolic_fiser.inference.order_evidence import order_loglik
from symbolic_fiser.inference.rewards import generator_rewards, order_sensitive
from symbolic_fiser.logic.subgoal import Subgoal
from symbolic_fiser.world import Obj

from inference_helpers import act, goal, loc, move, observe, pick, scene, thing

SOME_BOX = Subgoal("forall", "book", "inside", None, "box")


def _box(name, where):
    return Obj(name, "RECEPTACLE", "misc", "box", ("has-inside",), relation="ontop", container=where, states={})


def _world():
    return scene(loc("floor"), loc("table"), loc("shelf"), _box("box#0", "table"), _box("box#1", "shelf"),
                 thing("book#0", "floor"), thing("book#1", "floor"), thing("book#2", "floor"))


def _observation(box: str, where: str):
    actions = [pick("book#0", "floor"), move("floor", where),
               act("human-put-inside-receptacle-at-location", "book#0", box, where)]
    return observe(_world().with_human(at="floor"), actions)


def _order(first_box: str) -> dict:
    other = "box#1" if first_box == "box#0" else "box#0"
    return {"floor": 0, "shelf": 1, "table": 2, first_box: 3, other: 4}


def test_the_order_that_aims_at_the_used_box_explains_the_actions_better():
    for box, where, other in (("box#0", "table", "box#1"), ("box#1", "shelf", "box#0")):
        traj = Trajectory(_observation(box, where))
        right = order_loglik(traj, (SOME_BOX,), _order(box))
        wrong = order_loglik(traj, (SOME_BOX,), _order(other))
        assert right > wrong + 1.0, (box, right, wrong)


def test_a_traced_order_and_an_agreeing_order_get_the_same_evidence():
    traj = Trajectory(_observation("box#0", "table"))
    ranks = _order("box#0")
    traced = TracedOrder(ranks)
    value = order_loglik(traj, (SOME_BOX,), traced)
    assert value == order_loglik(traj, (SOME_BOX,), ranks)
    same = {n: r + 10 for n, r in ranks.items()}  # the same relative order
    assert traced.agrees(same) and order_loglik(traj, (SOME_BOX,), same) == value
    assert not traced.agrees(_order("box#1"))  # the evidence asked which box comes first


def _all_orders():
    for locs in permutations(("floor", "shelf", "table")):
        for boxes in (("box#0", "box#1"), ("box#1", "box#0")):
            yield boxes[0], {n: r for r, n in enumerate(locs + boxes)}


def test_evidence_moves_the_reward_mixture_towards_the_explaining_order():
    obs = _observation("box#0", "table")
    traj = Trajectory(obs)
    world, w0 = obs.world, traj.states[0]
    assert set(location_order(w0, (SOME_BOX,), key=0)) == set(_order("box#0"))  # the names the orders rank
    rem = 4
    tables = {"box#0": [], "box#1": []}
    for first, order in _all_orders():
        tables[first].append(usefulness(world, (SOME_BOX,), rem, order).useful_rewards())
    # the box ranked first decides the tables: the two groups share none, so the weights matter
    assert not any(t in tables["box#1"] for t in tables["box#0"])

    def weight_of(mix, first):
        return sum(w for w, r in mix.components if r in tables[first])

    plain = generator_rewards(world, w0, (SOME_BOX,), rem, samples=8)
    weighted = generator_rewards(world, w0, (SOME_BOX,), rem, samples=8,
                                 evidence=lambda order: order_loglik(traj, (SOME_BOX,), order))
    assert abs(sum(w for w, _ in weighted.components) - 1) < 1e-9
    assert abs(weight_of(plain, "box#0") + weight_of(plain, "box#1") - 1) < 1e-9
    assert 0.2 < weight_of(plain, "box#0") < 0.8
    assert weight_of(weighted, "box#0") > max(0.9, weight_of(plain, "box#0") + 0.2)


def test_the_option_reaches_the_posteriors_reward_mixture_and_is_on_by_default():
    obs = _observation("box#0", "table")
    g = goal(1, SOME_BOX)
    off = infer_goals(obs, goals=[g], order_evidence=False)
    on = infer_goals(obs, goals=[g])
    assert on.config.order_evidence is True
    m_off, m_on = off.reward_mixture(g), on.reward_mixture(g)
    plain = generator_rewards(off.model.world, off.initial_world, g.subgoals, off.model.plan_cost(g))
    assert m_off == plain
    assert m_on != m_off
    assert on.reward_mixture(g, evidence=False) == m_off  # a caller may skip the evidence (light goals)


def test_the_ablation_agents_turn_the_option_off():
    from symbolic_fiser.agents.registry import get

    assert get("fiser-equal-orders").plan_config["order_evidence"] is False
    assert get("goal-oracle-equal-orders").plan_config["order_evidence"] is False
    assert get("fiser", order_evidence=False).plan_config == {"order_evidence": False}


def test_orders_that_all_give_one_table_need_no_evidence():
    # one box, on the floor with the books, the human there too: no tie for the order to break
    w = scene(loc("floor"), loc("table"), _box("box#0", "floor"), thing("book#0", "floor"), thing("book#1", "floor"))
    obs = observe(w.with_human(at="floor"), [pick("book#0", "floor"),
                                             act("human-put-inside-receptacle-at-location", "book#0", "box#0",
                                                 "floor")])
    traj = Trajectory(obs)
    assert order_sensitive(obs.world, (SOME_BOX,))
    calls = []

    def evidence(order):
        calls.append(order)
        return 0.0

    mix = generator_rewards(obs.world, traj.states[0], (SOME_BOX,), 2, evidence=evidence)
    assert mix == generator_rewards(obs.world, traj.states[0], (SOME_BOX,), 2)
    assert len(mix.components) == 1 and mix.components[0][0] == 1.0 and not calls


def test_explain_shows_the_order_evidence_of_an_order_sensitive_goal():
    from symbolic_fiser.commands.explain import Context, orders_section

    obs = _observation("box#0", "table")
    g = goal(1, SOME_BOX)
    sec = orders_section(Context(episode=None, posterior=infer_goals(obs, goals=[g])))
    (row,) = sec["data"]["goals"]
    assert len(row["equal_weights"]) == len(row["evidence_weights"]) >= 2
    moved = sum(abs(a - b) for a, b in zip(row["equal_weights"], row["evidence_weights"]))
    assert moved > 0.3  # the actions move the mixture (towards box#0's tables: the test above)
    assert row["useful_moved"] and all(abs(m["equal"] - m["evidence"]) >= 0.01 for m in row["useful_moved"])
    assert "tables, weights" in sec["lines"][0] and "→" in sec["lines"][0]
    off = orders_section(Context(episode=None, posterior=infer_goals(obs, goals=[g], order_evidence=False)))
    assert off["data"]["order_evidence"] is False
    one = scene(loc("floor"), loc("table"), loc("shelf"), thing("book#0", "floor"))  # a location target: one table
    g2 = goal(2, Subgoal("forall", "book", "ontop", "table", "table"))
    none = orders_section(Context(None, infer_goals(observe(one.with_human(at="floor"), [pick("book#0", "floor")]),
                                                    goals=[g2])))
    assert none["data"]["goals"] == [] and "No top goal" in none["lines"][0]


# -- operator orders (ranks) of an h_FF template ---------------------------------------------------------------

SOME_BOX_ONE_BOOK = Subgoal("exists", "book", "inside", None, "box")


def _rank(first_box: str) -> dict:
    other = "box#1" if first_box == "box#0" else "box#0"
    return {"floor": 0, first_box: 1, other: 2, "shelf": 3, "table": 4, "book#0": 5, "book#1": 6, "book#2": 7}


def test_the_rank_that_aims_at_the_used_box_explains_the_actions_better(monkeypatch):
    """On this scene h_FF ties the two boxes under every order (a fact of FF here, not of the evidence), so h_FF
    is replaced by one that aims at the first-ranked box's place: the observed walk to the table is then likely
    only under the ranks that put box#0 first, and the evidence says so."""
    from symbolic_fiser.inference.order_evidence import RankEvidence
    from symbolic_fiser.planning.human_strips import HumanDomain

    def ff(self, state, clauses):
        box = min(("box#0", "box#1"), key=lambda b: self.rank[b])
        place = {"box#0": "table", "box#1": "shelf"}[box]
        if ("at", "book#0", box) in state:
            return 0
        return 1 + (("h", place) not in state) + (("hold", "book#0") not in state)

    for box, where, other in (("box#0", "table", "box#1"), ("box#1", "shelf", "box#0")):
        ev = RankEvidence(Trajectory(_observation(box, where)), (SOME_BOX_ONE_BOOK,))
        assert ev.chunks, "the walk to the box is scored"
        monkeypatch.setattr(HumanDomain, "ff", ff)
        right, wrong = ev(_rank(box)), ev(_rank(other))
        monkeypatch.undo()
        assert right > wrong + 1.0, (box, right, wrong)
        assert ev(_rank(box)) == ev(_rank(other))  # the true h_FF: tied here


def test_rank_evidence_is_the_same_for_ranks_that_agree_on_the_objects_that_matter():
    from symbolic_fiser.inference.order_evidence import RankEvidence
    ev = RankEvidence(Trajectory(_observation("box#0", "table")), (SOME_BOX_ONE_BOOK,))
    ranks = _rank("box#0")
    assert ev(ranks) == ev({n: r + 10 for n, r in ranks.items()})  # the same relative order
    assert RankEvidence(Trajectory(_observation("box#0", "table")), ())(ranks) == 0.0  # no goal: no evidence


def test_goal_tables_weight_the_operator_orders_by_the_rank_evidence(monkeypatch):
    """`goal_tables` on an h_FF template passes the rank evidence to `table_mixture`, whose ranks are weighted
    ∝ exp(evidence); with RANK_EVIDENCE off (or the config's order evidence off) they are equal."""
    import importlib
    fiser = importlib.import_module("symbolic_fiser.agents.fiser")
    pair_rewards = importlib.import_module("symbolic_fiser.inference.pair_rewards")
    monkeypatch.setattr(fiser, "RANK_EVIDENCE", True)
    obs = _observation("box#0", "table")
    g = goal(60, SOME_BOX_ONE_BOOK)
    post = infer_goals(obs, goals=[g])
    calls = iter([{("book#1", None): -2.0}, {("book#2", None): -2.0}])
    monkeypatch.setattr(pair_rewards, "_scored", lambda *a, **k: next(calls))
    seen = []

    def fake_evidence(rank):
        seen.append(rank)
        return 0.0 if len(seen) == 1 else float(__import__("math").log(3.0))
    oe = importlib.import_module("symbolic_fiser.inference.order_evidence")
    monkeypatch.setattr(oe, "RankEvidence", lambda *a, **k: fake_evidence)
    mix = fiser.goal_tables(post, g, "bring_me", True, samples=2)
    assert len(seen) == 2
    assert sorted(round(w, 6) for w, _ in mix) == [0.25, 0.75]
    calls = iter([{("book#1", None): -2.0}, {("book#2", None): -2.0}])
    seen.clear()
    monkeypatch.setattr(fiser, "RANK_EVIDENCE", False)
    mix = fiser.goal_tables(post, g, "bring_me", True, samples=2)
    assert not seen and [round(w, 6) for w, _ in mix] == [0.5, 0.5]
