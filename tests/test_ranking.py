"""ranking: one tolerance, tie groups, the caller's keys before the canonical name (issue #12)."""
import numpy as np

from symbolic_fiser.ranking import TOL, at_least, order, same, snap


def test_snap_groups_values_equal_up_to_noise_and_keeps_real_differences():
    v = np.array([0.5, 0.5 + 1e-15, 0.3, 0.5 - 2e-16, 0.3 + 1e-6])
    s = snap(v)
    assert s[0] == s[1] == s[3] and s[2] != s[4] and s[4] > s[2]
    assert snap(np.zeros(0)).shape == (0,)
    assert snap([[0.2, 0.2 + 1e-13]]).shape == (1, 2)


def test_order_value_then_keys_in_order_then_name():
    v = [0.5, 0.5 + 1e-14, 0.5, 0.3]
    assert order(v, ["a", "b", "c", "d"]) == [0, 1, 2, 3]  # a three-way tie: by name
    assert order(v, ["c", "b", "a", "d"]) == [2, 1, 0, 3]
    assert order(v, ["a", "b", "c", "d"], [2, 1, 1, 0]) == [1, 2, 0, 3]  # the first key before the name
    assert order(v, ["a", "b", "c", "d"], [1, 1, 1, 0], [0.0, 0.0, -1.0, 0.0]) == [2, 0, 1, 3]  # then the second
    assert order(v, ["a", "b", "c", "d"], [1, 0, 1, 0], [0.0, 0.0, -1.0, 0.0]) == [1, 2, 0, 3]
    assert order(v, np.array([3, 2, 1, 0])) == [2, 1, 0, 3]  # integer tie keys are compared as numbers
    assert order(v, ["a", "b", "c", "d"], descending=False)[0] == 3


def test_order_is_unchanged_by_noise_below_the_tolerance():
    rng = np.random.default_rng(0)
    v = np.round(rng.random(200), 2)  # many exact ties
    names = [f"o{i}" for i in range(200)]
    keys = rng.integers(0, 3, 200)
    ref = order(v, names, keys)
    for _ in range(5):
        assert order(v + rng.uniform(-1e-12, 1e-12, 200), names, keys) == ref


def test_thresholds_with_the_tolerance():
    assert at_least(0.4 - 1e-12, 0.4) and not at_least(0.4 - 1e-6, 0.4)
    assert same(1.0, 1.0 + TOL / 2) and not same(1.0, 1.0 + 2 * TOL)


def test_choose_expected_prefers_the_shorter_plan_among_equal_values(monkeypatch):
    """Two objects with the same expected success: the shorter hand-over plan wins, whatever the names say."""
    from types import SimpleNamespace

    from symbolic_fiser.agents import fiser

    ext = np.array([[True, False], [False, True]])  # two meanings, one object each, equally likely: E = 0.5 each
    result = SimpleNamespace(names=["a#0", "b#0"], pragmatic=np.array([0.5, 0.5]),
                             meaning_weights=np.array([0.5, 0.5]), extension=ext)
    monkeypatch.setattr(fiser, "plan_lengths", lambda world, names: {"a#0": 6, "b#0": 4})
    pick, why = fiser.choose_expected(result, world=None)
    assert pick == "b#0" and [r["value"] for r in why["near_ties"]] == [0.5, 0.5]
    monkeypatch.setattr(fiser, "plan_lengths", lambda world, names: {"a#0": 4, "b#0": 4})
    result.pragmatic = np.array([0.5, 0.5 + 1e-13])  # a tie up to noise: the name decides, not the last bits
    assert fiser.choose_expected(result, world=None)[0] == "a#0"
    result.pragmatic = np.array([0.4, 0.6])  # a real difference in the listener's score decides before the name
    assert fiser.choose_expected(result, world=None)[0] == "b#0"
