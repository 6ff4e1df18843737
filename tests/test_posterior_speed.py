"""The posterior's shortcuts (inference/posterior.py, inference/likelihood.py) give what the plain computations
give: the head of the ranking without every goal's key rank, hand-overs and sub-goal weights shared by goals
with the same parts, the implied slots and the remaining plans on the goals that can have them."""
import numpy as np
import pytest

from conftest import full_dev_files, needs_full_dev
from symbolic_fiser import logic
from symbolic_fiser.episode import load_episode
from symbolic_fiser.inference import infer_goals
from symbolic_fiser.inference import posterior as P
from symbolic_fiser.inference.likelihood import GoalIndex, Trajectory, _remaining_plans
from symbolic_fiser.planning.cost import implied_slots
from symbolic_fiser.ranking import at_least


@pytest.fixture(scope="module")
def posts():
    full = logic.load_domain(space="full")
    files = full_dev_files()
    return [infer_goals(load_episode(f).observation, full) for f in files[:: max(1, len(files) // 6)]]


def _full_most_probable(post, mass, limit=None):
    order = np.asarray(P.ranked_goals(post.probs, post.goals, P.key_ranks(post.goals)), dtype=np.int64)
    cum = np.cumsum(post.probs[order])
    k = int(np.argmax(at_least(cum, mass))) + 1 if at_least(cum[-1:], mass).any() else len(order)
    if limit is not None:
        k = min(k, limit)
    return [int(i) for i in order[:k]]


def _fresh(post, probs):
    """The posterior with `probs` and a cache of its own (no key ranks kept)."""
    return P.GoalPosterior(post.goals, np.asarray(probs, dtype=np.float64), post.log_prior, post.log_likelihood,
                           post.history, post.config, post.model)


def _check(post):
    ref = P.ranked_goals(post.probs, post.goals, P.key_ranks(post.goals))
    for mass in (1 - 1e-4, 0.5, 0.999999):
        assert post.most_probable(mass) == _full_most_probable(post, mass)
        assert post.most_probable(mass, 3) == _full_most_probable(post, mass, 3)
    for k in (1, 5, 40):
        assert [g.key for g, _ in post.top(k)] == [post.goals[i].key for i in ref[:k]]


@needs_full_dev
def test_head_of_the_ranking_is_the_full_rankings(posts):
    for post in posts:
        _check(_fresh(post, post.probs))


@needs_full_dev
def test_head_of_the_ranking_with_ties(posts):
    """Tie groups (small: sorted by key; large: the full key ranks) and a reweighted posterior sharing the
    cache rank as the full ranking does."""
    rng = np.random.default_rng(5)
    post = posts[0]
    n = len(post.goals)
    few = np.zeros(n)
    few[rng.choice(n, 7, replace=False)] = 1.0  # one tie group of 7 holding all the mass
    few[rng.choice(n, 3, replace=False)] += 1e-12  # equal up to the tolerance: the same group
    many = np.ones(n)  # one group larger than HEAD_KEYS
    steps = np.repeat([4.0, 2.0, 1.0], [3, 5, n - 8])[rng.permutation(n)]
    for probs in (few, many, steps):
        probs = probs / probs.sum()
        _check(_fresh(post, probs))
        _check(post.reweighted(probs))  # shares the cache (and the key ranks once kept) with `post`
    assert len(post.top(10 ** 9)) == n


@needs_full_dev
def test_shared_handovers_and_weights_are_each_goals_own(posts):
    for post in posts:
        live = post.most_probable(1 - 1e-4, 200)
        for i in live:
            g = post.goals[i]
            assert post.rewards(g) == {k: float(v) for k, v in post.model.handover(g).items()}
            fresh = _fresh(post, post.probs)
            assert post.subgoal_weights(g) == fresh.subgoal_weights(g)


def _implied_every_row(idx):
    """`GoalIndex.implied` as it was: every pair of slots on every goal."""
    keys: dict = {}
    kid = np.array([keys.setdefault((s.subject_type, s.subject, s.relation, s.target, s.target_type), len(keys))
                    if s.quantifier == "forall" else -1 for s in idx.subgoals] or [-1])
    K = np.where(idx.valid, kid[idx.Gc], -1)
    mask = np.zeros(idx.G.shape, dtype=bool)
    for a in range(K.shape[1]):
        for b in range(K.shape[1]):
            if a != b:
                for r in np.flatnonzero((K[:, a] == K[:, b]) & (K[:, a] >= 0) & (idx.G[:, a] != idx.G[:, b])):
                    x, y = idx.subgoals[idx.G[r, a]], idx.subgoals[idx.G[r, b]]
                    mask[r, b] |= implied_slots([x, y]) == {1}
    return mask if mask.any() else None


@needs_full_dev
def test_implied_and_remaining_plans_equal_the_plain_computations(posts):
    """`GoalIndex.implied` against every pair of slots on every goal, and `_remaining_plans` against
    `CostModel.plan_cost` on the goals with implied slots or two tools and a sample of the rest."""
    rng = np.random.default_rng(2)
    n_implied = n_two_tools = 0
    for post in posts:
        goals, model = post.goals, post.model
        idx = GoalIndex(goals, reads=model.state_reads)
        implied, want = idx.implied(), _implied_every_row(idx)
        assert (implied is None) == (want is None)
        if want is not None:
            assert np.array_equal(implied, want)
            n_implied += int(want.any(axis=1).sum())
        costs = [model.subgoal(s) for s in idx.subgoals]
        sat = np.array([c.satisfied for c in costs])
        unsat = idx.valid & ~idx.gather(sat, True)
        remaining = _remaining_plans(idx, costs, model, unsat)
        n_tools = np.array([len(model.state_tools_used(c.states)) if c.states and not c.satisfied else 0
                            for c in costs])
        two = np.flatnonzero(np.where(unsat, n_tools[idx.Gc], 0).sum(axis=1) >= 2)
        n_two_tools += len(two)
        special = set(two[:100].tolist()) | (set() if want is None else set(
            np.flatnonzero(want.any(axis=1))[:100].tolist()))
        rows = sorted(special | set(rng.choice(len(goals), size=min(100, len(goals)), replace=False).tolist()))
        for r in rows:
            assert remaining[r] == model.plan_cost(goals[r])
    assert n_implied > 0 and n_two_tools > 0  # both shortcuts were exercised


def test_floor_log_is_the_whole_row_expression():
    """`_floor_log` (the log only on the goals a pick or a put can explain) gives the row, bit for bit, that the
    log of the whole row gives."""
    from symbolic_fiser.inference.likelihood import _floor_log
    rng = np.random.default_rng(3)
    n, eta, floor = 1000, 0.1, 1 / 37
    for k in (0, 1, 17, 1000):
        rows = np.sort(rng.choice(n, k, replace=False))
        total = np.zeros(n)
        total[rows] = rng.random(k)
        want = np.log((1 - eta) * total + eta * floor)
        got = _floor_log(rows, (1 - eta) * total[rows] + eta * floor, n, eta * floor)
        assert np.array_equal(got, want)
        chunk = np.zeros(n)
        chunk[rows] = rng.random(k) * total[rows]
        want = np.log((1 - eta) * chunk + eta * 0.01) - np.log((1 - eta) * total + eta * floor)
        on = np.log((1 - eta) * chunk[rows] + eta * 0.01) - np.log((1 - eta) * total[rows] + eta * floor)
        got = _floor_log(rows, on, n, None, np.log(np.array([eta * 0.01])) - np.log(np.array([eta * floor])))
        assert np.array_equal(got, want)


def test_implied_without_forall_sub_goals():
    """Goals with no ∀ sub-goal (e.g. one ∃ goal, as an oracle gives) have no implied slot."""
    from symbolic_fiser.logic.subgoal import Subgoal

    class G:
        def __init__(self, *subgoals):
            self.subgoals = subgoals
            self.key = repr(subgoals)

    a = Subgoal("exists", "apple", "inside", "fridge#0", "fridge", False)
    b = Subgoal("exists", "pear", "ontop", "table#0", "table", False)
    assert GoalIndex([G(a), G(a, b)]).implied() is None
    assert _implied_every_row(GoalIndex([G(a), G(a, b)])) is None
