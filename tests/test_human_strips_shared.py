"""The human's STRIPS domain grounded once for every operator order (planning/human_strips.py `Grounding`) and
its h_FF on a shared relaxed planning graph give what grounding and searching per order gave (the reference:
tests/ff_reference.py, the old `ff`), on real scenes of every kind; the listener's h_FF tables
(inference/pair_rewards.py `FFScoring`) equal `pair_usefulness` with a fresh domain per order."""
from __future__ import annotations

import pickle
import random

import numpy as np
import pytest

from conftest import full_dev_files, needs_full_dev
from ff_reference import ReferenceFF
from symbolic_fiser import logic
from symbolic_fiser.episode import load_episode
from symbolic_fiser.generation.operators import pair_usefulness, relevance, robot_ops
from symbolic_fiser.inference.pair_rewards import FF_SCORINGS_KEPT, FFScoring, _ff_scoring, _scored, _tasks
from symbolic_fiser.kinds import kind_of
from symbolic_fiser.logic.subgoal import Subgoal
from symbolic_fiser.planning.human_strips import Grounding, HumanDomain
from test_generation_general import laundry_world

KINDS = ("bring_me", "move_to", "change_state")


def _rank(names, seed):
    rng = np.random.default_rng(seed)
    return {names[i]: r for r, i in enumerate(rng.permutation(len(names)))}


@pytest.fixture(scope="module")
def scenes():
    """(world, subgoals) of a few dev episodes: two grounded goals each (drawn with a fixed seed)."""
    files = full_dev_files()[5::30]
    domain = logic.load_domain().goal_space("full")
    rnd = random.Random(10)
    out = []
    for f in files:
        w = load_episode(f).observation.world
        goals = list(logic.ground_all_lazy(domain, w))
        for i in rnd.sample(range(len(goals)), 2):
            out.append((w, goals[i].subgoals))
    return out


def test_an_order_of_the_shared_grounding_is_the_grounding_in_that_order():
    w = laundry_world()
    sg = [Subgoal("forall", "shirt", "ontop", "bed", "bed", subject_states=(("dusty", False),))]
    g = Grounding(w, sg)
    for seed in range(4):
        d = HumanDomain(w, sg, rank=_rank([o.name for o in w], seed), grounding=g)
        assert d.ops == Grounding(w, sg, places_order=d.places).ops
    assert d.ops != g.ops  # (the order does change the operators' order)
    with pytest.raises(ValueError):
        HumanDomain(laundry_world(), sg, grounding=g)  # another world


@needs_full_dev
def test_shared_graph_ff_equals_the_per_order_search_on_dev_scenes(scenes):
    n = 0
    for w, sg in scenes:
        names = [o.name for o in w]
        for kind in KINDS:
            k = kind_of(kind)
            extra = relevance(w, sg, _tasks()).movable if k.argument == "none" else ()
            g = Grounding(w, sg, extra=extra)
            worlds = [w] + [op.after for op in robot_ops(k, w, sg, _tasks())][:8]
            for branch in ("earliest", "final"):
                for seed in (None, 1, 2):
                    rank = None if seed is None else _rank(names, seed)
                    d = HumanDomain(w, sg, rank=rank, branch=branch, grounding=g)
                    assert d.ops == Grounding(w, sg, extra=extra, places_order=d.places).ops
                    ref, clauses = ReferenceFF(d), d.clauses()
                    for x in worlds:
                        s = d.state_of(x)
                        assert d.ff(s, clauses) == ref.ff(s, clauses), (kind, branch, seed)
                        n += 1
    assert n > 300


@needs_full_dev
def test_ff_scoring_equals_pair_usefulness_with_a_domain_per_order(scenes):
    for w, sg in scenes[:4]:
        names = [o.name for o in w]
        for kind in KINDS:
            k = kind_of(kind)
            extra = relevance(w, sg, _tasks()).movable if k.argument == "none" else ()
            scoring = FFScoring(k, w, sg, _tasks())
            for seed in (None, 3):
                rank = None if seed is None else _rank(names, seed)
                cost = HumanDomain(w, sg, extra=extra, rank=rank).ff_from(w)
                want = pair_usefulness(k, w, sg, 7, _tasks(), cost=cost)
                got = scoring.usefulness(rank, 7)
                assert got.h_now == want.h_now and got.useful == want.useful and got.rewards == want.rewards


def test_a_world_keeps_the_last_scorings_only_and_pickles_without_them():
    w = laundry_world()
    goals = [(Subgoal("forall", "shirt", "ontop", t, t),) for t in ("bed", "table", "sink", "floor", "bed")]
    goals[-1] = (Subgoal("exists", "shirt", "ontop", "bed", "bed"),)
    first = _ff_scoring(kind_of("move_to"), w, goals[0], _tasks())
    assert _ff_scoring(kind_of("move_to"), w, goals[0], _tasks()) is first  # kept: the orders share it
    tables = [_scored("move_to", w, g, 5, rank=_rank([o.name for o in w], 1)) for g in goals]
    assert len(w.__dict__["_ff_scorings"]) == FF_SCORINGS_KEPT
    assert _ff_scoring(kind_of("move_to"), w, goals[0], _tasks()) is not first  # dropped, made again
    back = pickle.loads(pickle.dumps(w))
    assert back == w and not back.__dict__.get("_ff_scorings")
    assert _scored("move_to", back, goals[1], 5, rank=_rank([o.name for o in w], 1)) == tables[1]


class _PlainGrounding(Grounding):
    """The grounding with the pick-and-put loops going through the generic `_add` (the reference the bulk adders
    must equal)."""

    def _add_pick_put(self, x, l, at, into, put):
        held, here = ("hold", x), ("at", x, l)
        self._add("human-pick-up-at-location", (x, l), l, (at, ("empty",), here) + into, (held,),
                  (here, ("empty",)))
        self._add(put, (x, l), l, (at, held) + into, (here, ("empty",)), (held,))

    def _add_rec_pick_put(self, plain_movers, r, l, reach, put):
        for x in plain_movers:
            if x == r:
                continue
            held, inside = ("hold", x), ("at", x, r)
            self._add("human-pick-up-from-receptacle-at-location", (x, r, l), l,
                      reach + (("empty",), inside), (held,), (inside, ("empty",)))
            self._add(put, (x, r, l), l, reach + (held,), (inside, ("empty",)), (held,))


def _internals(g):
    return (g._meta, g._pre_ids, g._pre_lens, g._add_ids, g._add_lens, g._del_ids, g._del_lens, g._slots,
            list(g._ids), g.facts, g.pre_flat.tolist(), g.add_flat.tolist(), g.ops)


@needs_full_dev
def test_bulk_pick_and_put_adders_equal_the_generic_add_on_dev_scenes(scenes):
    for w, sg in scenes:
        extra = relevance(w, sg, _tasks()).movable
        for ex in ((), extra):
            g, ref = Grounding(w, sg, extra=ex), _PlainGrounding(w, sg, extra=ex)
            assert len(g._meta) > 0
            assert _internals(g) == _internals(ref)


def _state_reference(g, world):
    """`Grounding.state_of` as it read every object each time."""
    facts = set()
    if world.human_at is not None:
        facts.add(("h", world.human_at))
    facts.add(("hold", world.human_holding) if world.human_holding else ("empty",))
    for n in g.tracked:
        c = world[n].container
        if c is not None:
            facts.add(("at", n, c))
    for n in sorted(g.tracked | set(g.places) | set(g.static_recs)):
        o = world[n]
        for k in g._state_keys(o):
            facts.add(("s", n, k, bool(o.states[k])))
    return frozenset(facts)


@needs_full_dev
def test_state_of_the_worlds_one_robot_operator_apart_is_read_afresh(scenes):
    changed = 0
    for w, sg in scenes:
        for kind in KINDS:
            k = kind_of(kind)
            extra = relevance(w, sg, _tasks()).movable if k.argument == "none" else ()
            g = Grounding(w, sg, extra=extra)
            now = g.state_of(w)
            for op in robot_ops(k, w, sg, _tasks()):
                s = g.state_of(op.after)
                assert s == _state_reference(g, op.after)
                assert g.state_of(w) == now
                changed += s != now
    assert changed > 0
