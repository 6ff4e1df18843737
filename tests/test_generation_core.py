"""Scene sampler, the human's planner and the cut-off rule of the episode generator."""
import numpy as np
import pytest

from symbolic_fiser.actions.human import HumanAction, replay
from symbolic_fiser.generation.cutoff import cut_off, draw_stop_step
from symbolic_fiser.generation.goals import GoalNotFillable, fill_goal, goal_ids, goal_pddl
from symbolic_fiser.generation.human_planner import NoPlan, SubgoalSearch, goal_cost, plan_goal, plan_subgoal
from symbolic_fiser.generation.placement import load_placement
from symbolic_fiser.generation.scene import sample_scene
from symbolic_fiser.logic.subgoal import Subgoal

from gen_worlds import books_world


@pytest.fixture(scope="module")
def placement():
    return load_placement()


# -- scene ---------------------------------------------------------------------------------------------------
def test_scene_is_deterministic_and_valid(placement):
    a = sample_scene(placement, np.random.default_rng(5))
    b = sample_scene(placement, np.random.default_rng(5))
    assert a == b
    assert a != sample_scene(placement, np.random.default_rng(6))
    for seed in range(20):
        w = sample_scene(placement, np.random.default_rng(seed))
        assert 150 <= len(w) <= 320
        assert len(w.locations) == 16 and w.human_at == "floor"
        for o in w:
            info = placement.types[o.type]
            assert (o.cls, o.subclass, o.abilities) == (info.cls, info.subclass, info.abilities)
            if o.is_location:
                continue
            assert o.name.split("#")[0] == o.type and 0 <= o.index <= 2
            c = w[o.container]
            assert (o.relation, c.type) in info.positions
            assert o.relation == c.child_relation
            assert len(w.chain(o.name)) <= 2 and w[w.chain(o.name)[-1]].is_location
            # the states an object has follow its abilities
            assert ("open" in o.states) == ("openable" in o.abilities)
            assert ("dusty" in o.states) == ("dustyable" in o.abilities)
            assert ("color" in o.states) == ("has-color" in o.abilities)
            if "frozen" in o.states:
                assert o.states["frozen"] == (o.relation == "inside" and o.container == "refrigerator")
            if "open" in o.states:
                assert o.states["open"] is False


def test_scene_counts_follow_the_rules(placement):
    w = sample_scene(placement, np.random.default_rng(11))
    per_type = {}
    for o in w:
        if not o.is_location:
            per_type.setdefault((o.subclass, o.type), []).append(o.name)
    subclasses = {}
    for (sub, t), names in per_type.items():
        subclasses.setdefault(sub, []).append(len(names))
    assert len(subclasses["cutlery"]) == 3 and len(subclasses["tableware"]) >= 3
    assert subclasses["box"] == [3] and subclasses["ashcan"] == [3]
    for sub, counts in subclasses.items():
        assert all(1 <= n <= 3 for n in counts)


# -- goals ---------------------------------------------------------------------------------------------------
def test_goal_filling_respects_slot_rules(placement):
    rng = np.random.default_rng(0)
    filled = 0
    for i in range(60):
        w = sample_scene(placement, rng)
        g = goal_ids()[i % len(goal_ids())]
        try:
            goal = fill_goal(g, w, rng)
        except GoalNotFillable:
            continue
        filled += 1
        for s in goal.subgoals:
            assert w.of_type(s.subject_type)
            assert s.target is None or s.target in w
        if g in (52, 62, 63, 64, 24, 32):
            types = [s.subject_type for s in goal.subgoals]
            assert len(set(types)) == len(types)
        if g == 30:
            assert len({s.subject_type for s in goal.subgoals}) == 1
        if g == 35:
            assert len({s.target for s in goal.subgoals[:3]}) == 3
    assert filled >= 50


def test_goal_text_is_the_benchmarks():
    s = Subgoal("forall", "cube", "inside", None, "box", True)
    assert goal_pddl([s]) == ("(and (exists (?y - phyobj) (and (type-box ?y) (forall (?x - phyobj) (or (not "
                              "(type-cube ?x)) (and (inside ?x ?y)(not (open ?y)) ))))))")
    e = Subgoal("exists", "calculator", "ontop", "table", "table")
    assert goal_pddl([e]) == "(and (exists (?x - phyobj) (and (type-calculator ?x) (ontop ?x table))))"


# -- the human's planner ---------------------------------------------------------------------------------------
def test_plan_into_closed_box_is_optimal_and_valid():
    w = books_world()
    sg = Subgoal("forall", "book", "inside", "box#0", "box")
    for seed in range(5):
        plan = plan_subgoal(w, sg, np.random.default_rng(seed))
        end = replay(w, plan)[-1]  # HumanAction.apply checks every step
        assert sg.satisfied(end)
        # 3 books x (pick + put), open box, open cabinet, moves: bed, table, bed, table, cabinet, table = 14
        assert len(plan) <= 15
        names = [a.name for a in plan]
        assert names.count("human-open-receptacle-at-location") == 1
        assert names.count("human-open-location") == 1


def test_reused_search_draws_the_same_plans_as_fresh_searches():
    # the memoised h and successors must not change what a run with given tie keys returns
    w = books_world()
    for sg in (Subgoal("forall", "book", "inside", "box#0", "box"),
               Subgoal("forall", "book", "inside", None, "box", target_closed=True)):
        search = SubgoalSearch(w, sg)
        plans = [search.plan(np.random.default_rng(seed)) for seed in range(12)]
        fresh = [plan_subgoal(w, sg, np.random.default_rng(seed)) for seed in range(12)]
        assert plans == fresh
        assert search._h and search._succ  # the memo is in use


def test_plan_with_existential_target_and_closed_requirement():
    w = books_world()
    sg = Subgoal("forall", "book", "inside", None, "box", target_closed=True)
    plan = plan_subgoal(w, sg, np.random.default_rng(1))
    end = replay(w, plan)[-1]
    assert sg.satisfied(end)
    assert plan[-1].verb == "close"
    boxes = {a.container for a in plan if a.verb == "put"}
    assert len(boxes) == 1


def test_satisfied_subgoal_gives_empty_plan_and_goal_cost_zero():
    w = books_world()
    sg = Subgoal("forall", "notebook", "ontop", "table", "table")
    assert plan_subgoal(w, sg, np.random.default_rng(0)) == ()
    assert goal_cost(w, [sg]) == 0


def test_goal_cost_counts_the_relaxed_plan():
    w = books_world()
    sg = Subgoal("forall", "book", "inside", "box#0", "box")
    # picks 3 + puts 3 + locations {bed, cabinet, table} 3 + opens {cabinet, box#0} 2
    assert goal_cost(w, [sg]) == 11
    # holding book#0 at the floor: no pick for it, but a put to free the hand before the next pick
    held = w.with_object(w["book#0"].placed(None, None)).with_human(holding="book#0")
    assert goal_cost(held, [sg]) == 11
    # ... unless it can go straight into the (open) box where the human stands: picks 2 + puts 3 +
    # locations {bed, cabinet} 2 + open cabinet 1
    opened = held.with_object(held["box#0"].with_state("open", True)).with_human(at="table")
    assert goal_cost(opened, [sg]) == 8


def test_unreachable_subgoal_raises():
    w = books_world()
    with pytest.raises(NoPlan):
        plan_subgoal(w, Subgoal("forall", "book", "inside", None, "ashcan"), np.random.default_rng(0))


def test_plans_on_sampled_scenes_reach_each_subgoal(placement):
    rng = np.random.default_rng(3)
    for i in range(25):
        w = sample_scene(placement, rng)
        try:
            goal = fill_goal(goal_ids()[i], w, rng)
        except GoalNotFillable:
            continue
        plan, end = plan_goal(w, goal.subgoals, rng)
        states = replay(w, plan.actions)
        assert states[-1] == end
        k = 0
        for sg, sub in zip(plan.order, plan.sub_plans):  # each sub-goal holds right after its own sub-plan
            k += len(sub)
            assert sg.satisfied(states[k])


# -- the cut-off rule ------------------------------------------------------------------------------------------
def _act(verb):
    names = {"move": "human-move", "pick": "human-pick-up-at-location", "put": "human-put-ontop-location",
             "open": "human-open-location"}
    return HumanAction(names[verb], verb, target="x", location="floor", container="floor")


def _plan(s):
    return tuple(_act({"m": "move", "k": "pick", "p": "put", "o": "open"}[c]) for c in s)


def test_cutoff_stops_only_with_empty_hand():
    plans = [_plan("mkmpmkmp")]
    c = cut_off(plans, [True], stop_step=2)  # after 'm k' the hand is full: carry on to after the put
    assert c.done == 4 and c.left == 4 and c.keep


def test_cutoff_never_stops_before_a_new_forall_subgoal():
    plans = [_plan("mkmp"), _plan("mkmp")]
    c = cut_off(plans, [True, True], stop_step=4)
    assert c.done == 5 and c.subgoal_done == (4, 1)
    c = cut_off(plans, [True, False], stop_step=4)  # an ∃ sub-goal may be left untouched
    assert c.done == 4 and c.subgoal_done == (4, 0)


def test_cutoff_drops_short_trajectories():
    assert not cut_off([_plan("mkp")], [True], stop_step=0).keep  # stops after the move: 1 action
    assert not cut_off([_plan("mkpmkp")], [True], stop_step=6).keep  # runs to the end: nothing left


def test_stop_step_range():
    rng = np.random.default_rng(0)
    for total in (5, 6, 9, 20, 33):
        draws = {draw_stop_step(total, rng) for _ in range(300)}
        assert min(draws) == (total - 4) // 2 and max(draws) == total - 5
    assert draw_stop_step(4, rng) == 0


def test_benchmark_quirk_carry_tie_and_location_order():
    w = books_world().with_human(at="table")
    sg = Subgoal("forall", "book", "inside", "box#0", "box")
    plain = goal_cost(w, [sg])
    # the location first in the order is where the box rests: the relaxed plan puts directly, no inflation
    assert goal_cost(w, [sg], order={"table": 0, "bed": 1, "cabinet": 2, "floor": 3}) == plain
    # another location first: the relaxed plan carries the box there first (pick it, put it down) = +2
    assert goal_cost(w, [sg], order={"bed": 0, "table": 1, "cabinet": 2, "floor": 3}) == plain + 2
    # ... and to a location not otherwise needed, one move more
    assert goal_cost(w, [sg], order={"floor": 0, "table": 1, "bed": 2, "cabinet": 3}) == plain + 3
    # away from the box there is no tie
    away = w.with_human(at="floor")
    assert goal_cost(away, [sg], order={"floor": 0, "table": 1}) == goal_cost(away, [sg])


def test_location_order_covers_the_relevant_locations(placement):
    from symbolic_fiser.generation.relaxed import location_order, relevant_locations
    rng = np.random.default_rng(4)
    w = sample_scene(placement, rng)
    goal = fill_goal(26, w, rng)
    locs = relevant_locations(w, goal.subgoals)
    assert "floor" in locs and all(w[l].is_location for l in locs)
    order = location_order(w, goal.subgoals, rng)
    assert sorted(order) == locs and sorted(order.values()) == list(range(len(locs)))


def test_placement_file_is_what_the_conversion_script_derives():
    import importlib.util
    import json
    from pathlib import Path
    from conftest import ROOT, SHARED
    ref = SHARED / "reference" / "handmethat"
    if not (ref / "nodes.json").is_file():
        pytest.skip("../shared/reference/handmethat not present")
    spec = importlib.util.spec_from_file_location("convert_placement", ROOT / "scripts" / "convert_placement.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    derived = mod.convert(ref)
    shipped = json.loads((ROOT / "domains" / "handmethat" / "placement.json").read_text())
    assert derived == shipped
    # the derived facts: receptacles start on locations; food may start on a tray, things in a package
    assert all(placement_type_ok(t) for t in derived["types"].values())
    assert ["ontop", "tray"] in derived["types"]["cookie"]["positions"]
    assert ["inside", "package"] in derived["types"]["notebook"]["positions"]


def placement_type_ok(t):
    if t["class"] == "LOCATION":
        return "positions" not in t
    return all(rel in ("inside", "ontop") for rel, _ in t["positions"])
