"""The general grounder's shortcuts (grounding_general.py) give the same goals as the plain backtracking."""
import pytest

from conftest import full_dev_files, needs_full_dev
from symbolic_fiser.episode import load_episode
from symbolic_fiser.logic import grounding_general as gg
from symbolic_fiser.logic import load_domain
from symbolic_fiser.logic.grounding import _subclass_types


@pytest.fixture(scope="module")
def full():
    return load_domain(space="full")


def _labels(full, tid, pair):
    plan = gg._compiled(full.template(tid))[0]
    return None if pair is None else tuple(plan.variables[i].label for i in pair)


def test_symmetry_found_only_where_the_sub_goals_allow_it(full):
    assert _labels(full, 0, gg._compiled(full.template(0))[4]) == ("basket#a", "basket#b")
    assert _labels(full, 50, gg._compiled(full.template(50))[4]) == ("plate#a", "plate#b")
    # 44: three boxes with different contents; 43: box#b also holds a free snack; no swap maps them onto themselves
    assert gg._compiled(full.template(44))[4] is None or gg._compiled(full.template(44))[0].patterns == ()
    assert gg._compiled(full.template(43))[4] is None


@needs_full_dev
@pytest.mark.parametrize("tid", [0, 28, 50, 61, 43, 5])
def test_same_goals_as_without_the_shortcuts(full, tid, monkeypatch):
    """With the symmetry switched off (every filling made, repeats dropped by key) the goals, their order and
    their slot values are the same."""
    template = full.template(tid)
    for f in full_dev_files()[:6]:
        world = load_episode(f).observation.world
        st = _subclass_types(world, full)
        fast = gg.ground_general(template, world, st)
        plan, reads, at_level, fixed, _ = gg._compiled(template)
        with monkeypatch.context() as m:
            m.setattr(gg, "_compiled", lambda t: (plan, reads, at_level, fixed, None))
            slow = gg.ground_general(template, world, st)
        assert [(g.key, g.slot_values, g.subgoals) for g in fast] == \
               [(g.key, g.slot_values, g.subgoals) for g in slow]
