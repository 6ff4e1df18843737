"""Fidelity per kind against the benchmark's own episodes (../shared/data/hmt-full-dev, spec section 10): for the
same kind and goals, the generator's level mix and |A(g)|, |A(m)|, |A(u)| are not told apart from the benchmark's
by a goal-stratified permutation test at the 5 % level.

What the reference can tell is thin: hmt-full-dev has 31 move_to episodes on 18 of the project's 25 goals (1-2 a
goal), no bring_me on them (its bring_me episodes are on the other 44 goals) and no change_state on them (the
state goals are not in the domain yet). A test at this size misses differences of a few points in the level mix;
it catches gross ones (see the control below)."""
import numpy as np
import pytest

from conftest import FULL_DEV, needs_full_dev
from symbolic_fiser.generation.fidelity import (_level_tv, kind_fidelity, load_folder, permutation_p)
from symbolic_fiser.generation.goals import goal_ids
from symbolic_fiser.generation.run import generate

PER_GOAL = 12
SEED = 77


def test_permutation_p_tells_apart_what_differs_and_not_what_does_not():
    rng = np.random.default_rng(0)
    strata = np.repeat(np.arange(10), 20)
    same = rng.integers(1, 5, size=200)
    is_ref = np.tile(np.arange(20) < 3, 10)
    assert permutation_p(same, is_ref, strata, _level_tv, 500) > 0.05
    shifted = np.where(is_ref, 1, same)  # the reference all level 1
    assert permutation_p(shifted, is_ref, strata, _level_tv, 500) < 0.01
    # the observed labelling counts: p is never 0
    assert permutation_p(shifted, is_ref, strata, _level_tv, 50) >= 1 / 51


@pytest.fixture(scope="module")
def reference():
    return load_folder(FULL_DEV)


@pytest.fixture(scope="module")
def move_to(reference):
    goals = sorted({e["goal_idx"] for e in reference if e["_meaning"][0] == "move_to"} & set(goal_ids()))
    return generate(None, PER_GOAL * len(goals), SEED, goals=goals, kinds=["move_to"])


@needs_full_dev
def test_move_to_matches_the_benchmarks_episodes(move_to, reference):
    tests, info = kind_fidelity(move_to, reference, "move_to", n_perm=500)
    assert info["n_reference"] >= 20 and len(info["goals"]) >= 10
    assert [t.name for t in tests] == ["level mix % (1/2/3/4)", "mean log(1+|A(g)|)", "mean log(1+|A(m)|)",
                                       "mean log(1+|A(u)|)"]
    for t in tests:
        assert t.p > 0.05, (t.name, t.generated, t.reference, t.p)


@needs_full_dev
def test_the_test_rejects_another_kinds_episodes(reference):
    # control: bring_me episodes of the same goals, labelled move_to, differ from move_to's (A(u) of an unsaid
    # destination pairs each object with every position): the test must see it
    goals = sorted({e["goal_idx"] for e in reference if e["_meaning"][0] == "move_to"} & set(goal_ids()))
    other = generate(None, PER_GOAL * len(goals), SEED, goals=goals)
    for e in other:
        e["_meaning"] = ["move_to", e["_meaning"][1], None]
    tests, _ = kind_fidelity(other, reference, "move_to", n_perm=500)
    assert min(t.p for t in tests) < 0.05


# The goals outside v2 (the STRIPS human): a fast subset of goals here; benchmarks/generator_fidelity.py runs every
# goal the reference has (docs/generator.md has its figures).
FAST = {"bring_me": ([4, 6, 15, 17, 19, 20, 29, 34, 48, 49, 61], 4), "change_state": ([6, 15, 16, 29, 48], 6)}


@needs_full_dev
@pytest.mark.parametrize("kind", sorted(FAST))
def test_goals_outside_v2_match_the_benchmarks_episodes(kind, reference):
    goals, per = FAST[kind]
    eps = []
    for g in goals:
        eps += generate(None, per, SEED, goals=[g], kinds=[kind])
    tests, info = kind_fidelity(eps, reference, kind, n_perm=500)
    assert info["n_reference"] >= 8 and len(info["goals"]) >= 5
    for t in tests:
        assert t.p > 0.05, (kind, t.name, t.generated, t.reference, t.p)
