"""The general grounders' shared sub-goal resolution (`grounding_general._resolver`): one id per distinct
sub-goal, -1 for a sub-goal that can never be met on the scene, and both grounders give the same goals."""
import pytest

from conftest import full_dev_files, needs_full_dev
from symbolic_fiser.episode import load_episode
from symbolic_fiser.logic import grounding_general as gg
from symbolic_fiser.logic import load_domain
from symbolic_fiser.logic.grounding import _subclass_types


@pytest.fixture(scope="module")
def full():
    return load_domain(space="full")


@needs_full_dev
@pytest.mark.parametrize("tid", [0, 27])
def test_resolver_ids_are_shared_and_absent_types_fail(full, tid):
    world = load_episode(full_dev_files()[0]).observation.world
    template = full.template(tid)
    plan = gg._compiled(template)[0]
    resolve, made = gg._resolver(plan, world, world.types_present())
    st = _subclass_types(world, full)
    values = [None] * len(plan.variables)
    for i, v in enumerate(plan.variables):  # a whole filling from the scene's first candidates
        if v.kind == "S":
            values[i] = next(t for t in st.get(v.subclass, ()) if t in world.types_present())
        elif v.kind == "O":
            values[i] = sorted(world.of_type(v.type))[0]
        else:
            values[i] = sorted(world.of_type(values[v.slot_var]))[0]
    ids = [resolve(k, values) for k in range(len(plan.patterns))]
    assert all(i >= 0 for i in ids) and len(made) == len(set(ids))
    assert [resolve(k, values) for k in range(len(plan.patterns))] == ids  # the same sub-goal: the same id
    assert all(made[i][0].quantifier == plan.patterns[k].quantifier for k, i in enumerate(ids))
    # a type slot filled with a type the scene lacks: an exists sub-goal over it can never be met
    k = next((k for k, p in enumerate(plan.patterns) if p.quantifier == "exists"
              and plan.refs[k][0][0] == "var" and plan.variables[plan.refs[k][0][1]].kind == "S"), None)
    assert (k is None) == (tid == 0)  # goal 27 has such sub-goals, goal 0 none
    if k is not None:
        bad = list(values)
        bad[plan.refs[k][0][1]] = "no-such-type"
        assert resolve(k, bad) == -1


@needs_full_dev
@pytest.mark.parametrize("tid", [0, 28, 43, 50])
def test_eager_and_block_grounders_agree(full, tid):
    template = full.template(tid)
    for f in full_dev_files()[:4]:
        world = load_episode(f).observation.world
        st = _subclass_types(world, full)
        eager = gg.ground_general(template, world, st)
        block = gg.ground_general_block(template, world, st)
        assert [(g.key, g.slot_values, g.subgoals) for g in eager] == \
               [(block.goal(r).key, block.goal(r).slot_values, block.goal(r).subgoals) for r in range(len(block))]
