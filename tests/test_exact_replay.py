"""The exact-replay likelihood (inference/exact_replay.py) on tiny hand-made episodes checked by hand."""
import itertools

import numpy as np
import pytest

from symbolic_fiser.episode import Observation
from symbolic_fiser.generation.cutoff import cut_off
from symbolic_fiser.inference.exact_replay import (ExactReplay, ReplayConfig, Symmetry, cutoff_probability,
                                                    sound_candidates)
from symbolic_fiser.inference.likelihood import Trajectory
from symbolic_fiser.logic.subgoal import Subgoal

from gen_worlds import loc, thing, world
from inference_helpers import goal, move, pick, put_on


def books_on_bed():
    """book#0, book#1 on the bed, notebook#0 on the table; the human on the floor."""
    return world(loc("floor"), loc("table"), loc("bed"), loc("shelf"),
                 thing("book#0", "book", "bed"), thing("book#1", "book", "bed"),
                 thing("notebook#0", "notebook", "table"), at="floor")


def observe(w, actions):
    for a in actions:
        w = a.apply(w)
    return Observation("handmade", w, tuple(actions), "Give me that.")


SHELVE_BOOK0 = [move("floor", "bed"), pick("book#0", "bed"), move("bed", "shelf"), put_on("book#0", "shelf")]
BOOKS = Subgoal("forall", "book", "ontop", "shelf", "shelf")
NOTEBOOKS = Subgoal("forall", "notebook", "ontop", "shelf", "shelf")
BOOKS_TABLE = Subgoal("forall", "book", "ontop", "table", "table")


def replay(actions, **cfg):
    return ExactReplay(Trajectory(observe(books_on_bed(), actions)), ReplayConfig(**cfg))


def test_one_subgoal_by_hand():
    # The human's only plans for "every book on the shelf" from the floor: bed, pick one book, shelf, put, bed,
    # pick the other, shelf, put (L = 8); which book first is a tie (1/2 each). Cut-off: s uniform on {2, 3};
    # the first possible stop at or after s is step 4 (steps 2, 3: book in hand), so P(stop after 4) = 1.
    rep = replay(SHELVE_BOOK0)
    assert rep.likelihood((BOOKS,)) == pytest.approx(0.5)


def test_two_subgoals_by_hand():
    # books first (1/2): the book plan as above (1/2 for book#0 first), then the notebook from the shelf:
    # table, pick, shelf, put: L = 12, s uniform on {4..7}, and only s = 4 stops after 4 actions: 1/4.
    # notebook first (1/2): its first action is "move to table", not what the human did: 0.
    rep = replay(SHELVE_BOOK0)
    assert rep.likelihood((BOOKS, NOTEBOOKS)) == pytest.approx(0.5 * 0.5 * 0.25)
    assert rep.likelihood((NOTEBOOKS, BOOKS)) == pytest.approx(0.5 * 0.5 * 0.25)  # order of the tuple: no matter


def test_impossible_trajectory_has_zero_likelihood():
    # for "every book on the table" the planner puts book#0 on the table, never on the shelf
    rep = replay(SHELVE_BOOK0)
    assert rep.likelihood((BOOKS_TABLE,)) == 0.0
    # the sound pruning rule drops it too, and keeps the goals the planner could follow
    goals = [goal(58, BOOKS), goal(62, BOOKS, NOTEBOOKS), goal(3, BOOKS_TABLE)]
    assert sound_candidates(goals, rep.traj) == [0, 1]


def test_too_short_or_too_long_for_the_cutoff():
    # 2 actions: the generator drops episodes with fewer than 3 (Cutoff.keep)
    assert replay(SHELVE_BOOK0[:2]).likelihood((BOOKS,)) == 0.0
    # the whole book plan done (8 actions) leaves nothing: dropped; with the notebook left (4 actions), the
    # human stops after 8 only if s = 8 (s uniform on {4..7}): never
    whole = SHELVE_BOOK0 + [move("shelf", "bed"), pick("book#1", "bed"), move("bed", "shelf"),
                            put_on("book#1", "shelf")]
    rep = replay(whole)
    assert rep.likelihood((BOOKS,)) == 0.0
    assert rep.likelihood((BOOKS, NOTEBOOKS)) == 0.0


def test_symmetry_orbits():
    w = books_on_bed()
    sym = Symmetry(w, "book")
    plan = tuple(SHELVE_BOOK0)
    canon = sym.canonical(plan)
    assert sym.canonical(tuple(a if a.target != "book#0" else a.__class__(a.name, a.verb, "book#1", a.location,
                                                                         a.container, a.relation)
                               for a in plan)) == canon
    assert sym.orbit(canon) == 2  # one of the two books moved
    member, count = sym.completions(canon, plan[:2])
    assert member == plan and count == 1
    assert Symmetry(w, "notebook").group == {}


def _plan(structure):
    """Fake sub-plans of pick/put/move actions from a string per sub-goal ('m' move, 'p' pick, 'u' put)."""
    class A:
        def __init__(self, verb):
            self.verb = verb
    verbs = {"m": "move", "p": "pick", "u": "put"}
    return [[A(verbs[c]) for c in s] for s in structure]


@pytest.mark.parametrize("structure,forall", [
    (["mpmumpmu", "mpmu"], [True, True]),
    (["mpmu", "mpmumpmu", "mmpmu"], [True, False, True]),
    (["pmumpmu", "mpmupu"], [False, True]),
    (["mpmumpmumpmu"], [True]),
])
def test_cutoff_probability_matches_the_generators_rule(structure, forall):
    plans = _plan(structure)
    total = sum(len(p) for p in plans)
    lo, hi = ((total - 4) // 2, total - 5) if total >= 5 else (0, 0)
    done = [cut_off(plans, forall, stop_step=s) for s in range(lo, hi + 1)]
    flat = [a for p in plans for a in p]
    starts = set(itertools.accumulate([0] + [len(p) for p in plans[:-1]]))
    starts = {i for i, f, p in zip(sorted(starts), forall, plans) if f and p}
    holding, empty = False, []
    for a in flat:
        empty.append(not holding)
        holding = a.verb == "pick" or (holding and a.verb != "put")
    empty.append(not holding)
    for n in range(total + 1):
        want = np.mean([c.done == n and c.keep for c in done])
        possible = [t for t in range(n) if empty[t] and t not in starts]
        if n < total and (not empty[n] or n in starts):
            assert want == 0
            continue
        got = cutoff_probability(n, total, possible[-1] if possible else -1)
        assert got == pytest.approx(want), n


@pytest.mark.parametrize("index,true_key", [
    # seed 6262, episode 46-2-2: ashcan#1 carried to the refrigerator, both juices put in, then carried to the
    # bed where the book lies; the fast model puts 0.999 on "juice inside ashcan#1"
    (61, "46: forall book inside some ashcan & forall juice inside some ashcan"),
    # 62-43-2: both documents shelved, then a walk to the bed and package#0 opened (only a notebook is there)
    (1095, "62: forall document ontop shelf & forall notebook ontop shelf"),
])
def test_exact_posterior_on_generated_trailing_evidence(index, true_key):
    from symbolic_fiser.agents.fiser import true_goal_index
    from symbolic_fiser.episode import episode_from_dict
    from symbolic_fiser.generation.pipeline import Generator, generate_episode
    from symbolic_fiser.inference import infer_goals
    from symbolic_fiser.inference.exact_replay import exact_posterior

    ep = episode_from_dict(generate_episode(Generator.load(), 6262, index))
    fast = infer_goals(ep.observation, end_evidence=False)  # the fast model without the trailing evidence
    ti = true_goal_index(fast, ep.truth)
    assert fast.goals[ti].key == true_key
    ex = exact_posterior(fast, ReplayConfig(orders=64))
    assert not ex.fallback and ex.likelihood[ti] > 0
    assert int(np.argmax(ex.probs)) == ti and ex.probs[ti] > 0.9
    assert fast.probs[ti] < 0.5  # without the trailing evidence the fast model misses it
    # with it (the default), the goal that needs the trailing carry / open ranks first
    new = infer_goals(ep.observation)
    assert [g.key for g in new.goals] == [g.key for g in fast.goals]
    assert int(np.argmax(new.probs)) == ti and new.probs[ti] > 0.9


def test_sound_rule_reads_moves():
    # a walk to the table: only a goal with an object there (or a target there) can start with it
    traj = Trajectory(observe(books_on_bed(), [move("floor", "table")]))
    goals = [goal(58, BOOKS), goal(62, BOOKS, NOTEBOOKS), goal(3, BOOKS_TABLE)]
    assert sound_candidates(goals, traj) == [1, 2]
