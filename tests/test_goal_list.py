"""Lazy grounding (logic/goal_list.py, `ground_all_lazy`): the same goals, in the same order, with the same key
ranks, template ids and sub-goals as `ground_all`, and plan recognition on them gives the same posterior."""
import numpy as np
import pytest

from conftest import full_dev_files, needs_full_dev
from symbolic_fiser import logic
from symbolic_fiser.episode import load_episode
from symbolic_fiser.evaluation.plan_metrics import plan_digest
from symbolic_fiser.inference import infer_goals
from symbolic_fiser.inference.likelihood import GoalIndex
from symbolic_fiser.inference.posterior import key_ranks, template_log_prior
from symbolic_fiser.logic.goal_list import GoalList, _join_order_safe
from symbolic_fiser.logic.grounding_general import _first_of_each, _unique_rows


@pytest.fixture(scope="module")
def full():
    return logic.load_domain(space="full")


def _episodes(k=8):
    files = full_dev_files()
    return [load_episode(f) for f in files[:: max(1, len(files) // k)]]


def test_first_of_each_keeps_the_first_of_equal_rows_in_order():
    M = np.array([[3, 1], [0, 2], [3, 1], [0, 2], [5, 5], [3, 1]])
    assert _first_of_each(M).tolist() == [0, 1, 4]
    wide = np.array([[1] * 12, [2] * 12, [1] * 12, [1] * 11 + [2]])  # more columns than one int64 holds
    wide[:, 0] = [1000, 1000, 1000, 1000]
    assert _first_of_each(wide).tolist() == [0, 1, 3]
    uniq, inv = _unique_rows(wide)
    assert (uniq[inv] == wide).all() and len(uniq) == 3


def test_join_order_check():
    # tuple order of sorted keys == " & ".join order unless a key continues another with a character at or below
    # " &"; the check must say so, and be right when it says the orders agree
    assert _join_order_safe(["the a#1 inside b", "the a#1 inside b [sliced]", "forall c inside d"])
    assert not _join_order_safe(["x", "x !y"])
    assert not _join_order_safe(["x", "x "])
    for keys in (["a", "a b", "ab", "a [c]"], ["x", "x !y", "x y"]):
        rows = [sorted(p) for p in ([keys[0], keys[1]], [keys[0], keys[2]], [keys[1], keys[2]], [keys[0], keys[3 % len(keys)]])]
        if _join_order_safe(keys):
            assert sorted(rows) == sorted(rows, key=" & ".join)


@needs_full_dev
def test_lazy_grounding_is_the_eager_one(full):
    for ep in _episodes():
        world = ep.observation.world
        eager = logic.ground_all(full, world)
        lazy = logic.ground_all_lazy(full, world)
        assert isinstance(lazy, GoalList) and len(lazy) == len(eager)
        assert lazy.template_ids() == [g.template_id for g in eager]
        assert (lazy.key_ranks() == key_ranks(eager)).all()
        assert np.array_equal(template_log_prior(lazy), template_log_prior(eager))
        a, b = GoalIndex(eager), GoalIndex(lazy)
        assert a.subgoals == b.subgoals and np.array_equal(a.G, b.G)
        for x, y in zip(eager, lazy):
            assert (x.key, x.template_id, x.name, x.subgoals, x.slot_labels, x.slot_values) == \
                   (y.key, y.template_id, y.name, y.subgoals, y.slot_labels, y.slot_values)
        assert lazy[5] is lazy[5]  # a goal is made once (the posterior's caches key on its identity)


@needs_full_dev
def test_lazy_posterior_is_the_eager_one(full):
    for ep in _episodes(5):
        obs = ep.observation
        eager = infer_goals(obs, goals=logic.ground_all(full, obs.world))
        lazy = infer_goals(obs, full)
        assert isinstance(lazy.goals, GoalList)
        assert np.array_equal(eager.probs, lazy.probs)
        assert eager.most_probable(0.999, 64) == lazy.most_probable(0.999, 64)
        assert plan_digest(eager) == plan_digest(lazy)


@needs_full_dev
def test_gather_is_the_masked_lookup():
    """`GoalIndex.gather` (one look-up with the fill appended) equals the masked look-up, values and dtype."""
    ep = _episodes(2)[0]
    idx = GoalIndex(logic.ground_all_lazy(logic.load_domain(space="full"), ep.observation.world))
    rng = np.random.default_rng(0)
    for per_sub, fill in ((rng.random(idx.n_sub), 0), (rng.random(idx.n_sub) > 0.5, True),
                          (rng.random(idx.n_sub) > 0.5, False), (rng.integers(0, 9, idx.n_sub), 0),
                          (rng.random(idx.n_sub), 0.0)):
        want = np.where(idx.valid, per_sub[idx.Gc], fill)
        got = idx.gather(per_sub, fill)
        assert got.dtype == want.dtype and np.array_equal(got, want)


def test_lazy_grounding_on_the_v2_space():
    from conftest import dev_files
    files = dev_files()
    if not files:
        pytest.skip("../shared/data/hmt-v2-dev not present")
    v2 = logic.load_domain()
    for f in files[::200]:
        obs = load_episode(f).observation
        eager = infer_goals(obs, goals=logic.ground_all(v2, obs.world))
        lazy = infer_goals(obs, v2)
        assert [g.key for g in eager.goals] == [g.key for g in lazy.goals]
        assert np.array_equal(eager.probs, lazy.probs)


@needs_full_dev
def test_fast_likelihood_on_the_full_space_equals_the_reference(full):
    """`loglik_matrix_fast` (which scores only the goals a pick, put, close or state action can explain above the
    noise floor) equals the goal-by-goal reference on whole-benchmark episodes with closes and state actions,
    on the goals that explain the actions best and a sample of the rest."""
    from symbolic_fiser.inference.likelihood import ModelConfig, Trajectory, goal_loglik, loglik_matrix_fast
    cfg = ModelConfig()
    files = [f for f in full_dev_files() if "change_state" in f.name][:4] + full_dev_files()[:3]
    rng = np.random.default_rng(1)
    for f in files:
        obs = load_episode(f).observation
        goals = logic.ground_all_lazy(full, obs.world)
        traj = Trajectory(obs)
        fast = loglik_matrix_fast(goals, traj, cfg)
        total = fast.sum(axis=0)
        pick = set(np.argsort(-total, kind="stable")[:40].tolist()) | set(
            rng.choice(len(goals), size=min(60, len(goals)), replace=False).tolist())
        for i in sorted(pick):
            ref = goal_loglik(goals[i], traj, cfg)
            assert np.allclose(ref, fast[:, i], rtol=0, atol=1e-12), (f.name, goals[i].key)
