"""The cut-off's remaining plan for goals with states (`CostModel.plan_cost`), as the generator's human plans
them (generation/general.py: the sub-goals one after another, each by weighted A* over the human's STRIPS
domain): a tool kept in the hand is not put down, a tool two sub-goals use is fetched and soaked once, a tool
already in a switched-on sink costs the soak and the pick, the walk to where the human stands is not made, an
object the placement part carries adds no walk of its own, and a sub-goal another implies costs nothing more
(template 16). The fast likelihood computes the same."""
from __future__ import annotations

import numpy as np

from symbolic_fiser.inference.likelihood import ModelConfig, Trajectory, loglik_matrix, loglik_matrix_fast
from symbolic_fiser.logic.subgoal import Subgoal
from symbolic_fiser.planning.cost import CostModel, implied_slots
from symbolic_fiser.world import Obj

from inference_helpers import act, goal, loc, move, observe, pick, put_in, scene


def _clean(t, relation=None, target=None):
    return Subgoal("forall", t, relation, target, target, subject_states=(("dusty", False),))


def _towel(name, where, relation="ontop"):
    return Obj(name, "TOOL", "misc", "dishtowel", ("soakable",), relation=relation,
               container=where, states={"soaked": False})


def _kitchen(towel_in_sink=False, sink_on=False):
    sink = Obj("sink", "LOCATION", "inside", "sink", ("has-inside", "toggleable"), states={"toggled": sink_on})
    towel = _towel("dishtowel#0", "sink", "inside") if towel_in_sink else _towel("dishtowel#0", "countertop")
    bowl = Obj("bowl#0", "THING", "ontop", "bowl", ("dustyable", "dishtowel-cleanable"), relation="ontop",
               container="table", states={"dusty": True})
    mug = Obj("mug#0", "THING", "ontop", "mug", ("dustyable", "dishtowel-cleanable"), relation="ontop",
              container="shelf", states={"dusty": True})
    return scene(loc("table"), loc("countertop"), loc("shelf"), sink, towel, bowl, mug)


GOAL = goal(67, _clean("bowl"), _clean("mug"))


def test_a_tool_two_sub_goals_use_is_fetched_and_soaked_once():
    m = CostModel(_kitchen().with_human(at="table"))
    parts = m.parts(GOAL)
    assert all(p.states for p in parts)
    tool = m.tool_cost("dishtowel#0")
    # walk, pick; walk to the sink, switch it on, put, soak, pick
    assert tool == 2 + 5
    # each sub-goal alone: its clean, its walk and the tool (no put-down at the end)
    assert [p.plan for p in parts] == [1 + 1 + tool, 1 + 1 + tool]
    # the goal: the tool once; the human stands at the table, where the bowl is cleaned: one walk less
    assert m.plan_cost(GOAL) == parts[0].plan + parts[1].plan - tool - 1


def test_a_tool_in_a_switched_on_sink_costs_the_walk_the_soak_and_the_pick():
    on = CostModel(_kitchen(towel_in_sink=True, sink_on=True).with_human(at="table"))
    off = CostModel(_kitchen(towel_in_sink=True, sink_on=False).with_human(at="table"))
    assert on.tool_cost("dishtowel#0") == 3
    assert off.tool_cost("dishtowel#0") == 4
    # standing at the sink: the walk there is not made (what the generator's plan does next: soak, pick, walk,
    # clean, walk, clean)
    at_sink = CostModel(_kitchen(towel_in_sink=True, sink_on=True).with_human(at="sink"))
    assert at_sink.plan_cost(GOAL) == 6


def test_implied_sub_goals_cost_nothing_more():
    strong = Subgoal("forall", "shoe", "ontop", "floor", "floor", subject_states=(("dusty", False),))
    weak = Subgoal("forall", "shoe", "ontop", "floor", "floor")
    other = Subgoal("forall", "sock", "ontop", "floor", "floor")
    assert implied_slots([strong, weak]) == {1}
    assert implied_slots([weak, strong]) == {0}
    assert implied_slots([strong, other]) == set()
    assert implied_slots([weak, weak]) == set()  # equal sub-goals do not remove each other
    shoe = Obj("shoe#0", "THING", "ontop", "shoe", ("dustyable",), relation="ontop", container="shelf",
               states={"dusty": False})
    w = scene(loc("floor"), loc("shelf"), shoe).with_human(at="floor")
    both, one = goal(16, strong, weak), goal(16, strong)
    m = CostModel(w)
    assert m.plan_cost(both) == m.plan_cost(one) == 4  # walk, pick, walk, put


def test_fast_remaining_plan_equals_the_reference():
    w = _kitchen(towel_in_sink=False, sink_on=False)
    strong = Subgoal("forall", "bowl", "ontop", "shelf", "shelf", subject_states=(("dusty", False),))
    weak = Subgoal("forall", "bowl", "ontop", "shelf", "shelf")
    goals = [GOAL, goal(1, _clean("bowl")), goal(2, _clean("mug")), goal(16, strong, weak), goal(3, weak)]
    runs = [
        [pick("dishtowel#0", "countertop"), move("countertop", "sink"), act("human-toggle-on-location", "sink"),
         put_in("dishtowel#0", "sink")],
        [move("countertop", "sink"), act("human-toggle-on-location", "sink")],
        [pick("dishtowel#0", "countertop"), move("countertop", "sink"), act("human-toggle-on-location", "sink"),
         put_in("dishtowel#0", "sink"), act("human-soak-obj", "dishtowel#0", "sink"),
         pick("dishtowel#0", "sink"), move("sink", "table"),
         act("human-clean-obj-at-location", "bowl#0", "dishtowel#0", "table")],
    ]
    for actions in runs:
        obs = observe(w.with_human(at=actions[0].location), actions)
        traj = Trajectory(obs)
        cfg = ModelConfig()
        np.testing.assert_allclose(loglik_matrix_fast(goals, traj, cfg), loglik_matrix(goals, traj, cfg),
                                   rtol=0, atol=1e-9)


def test_a_tools_put_keeps_the_sub_goal_a_clean_made_the_one_in_progress():
    """The human soaks the towel (both sub-goals could use it: the tie goes to the first), cleans the mug (the
    second sub-goal is now in progress), sets the towel down and carries the mug away: the pick is that
    sub-goal's, not the noise floor's."""
    sink = Obj("sink", "LOCATION", "inside", "sink", ("has-inside", "toggleable"), states={"toggled": False})
    towel = _towel("dishtowel#0", "countertop")
    bowl = Obj("bowl#0", "THING", "ontop", "bowl", ("dustyable", "dishtowel-cleanable"), relation="ontop",
               container="table", states={"dusty": True})
    mug = Obj("mug#0", "THING", "ontop", "mug", ("dustyable", "dishtowel-cleanable"), relation="ontop",
              container="shelf", states={"dusty": True})
    w = scene(loc("table"), loc("countertop"), loc("shelf"), loc("cabinet"), sink, towel, bowl, mug)
    g = goal(68, Subgoal("forall", "bowl", "ontop", "cabinet", "cabinet", subject_states=(("dusty", False),)),
             Subgoal("forall", "mug", "ontop", "cabinet", "cabinet", subject_states=(("dusty", False),)))
    actions = [pick("dishtowel#0", "countertop"), move("countertop", "sink"), act("human-toggle-on-location", "sink"),
               put_in("dishtowel#0", "sink"), act("human-soak-obj", "dishtowel#0", "sink"),
               pick("dishtowel#0", "sink"), move("sink", "shelf"),
               act("human-clean-obj-at-location", "mug#0", "dishtowel#0", "shelf"),
               act("human-put-ontop-location", "dishtowel#0", "shelf"), pick("mug#0", "shelf")]
    obs = observe(w.with_human(at="countertop"), actions)
    traj = Trajectory(obs)
    cfg = ModelConfig(cutoff=False)  # the last action's own term, without the cut-off's
    ref = loglik_matrix([g], traj, cfg)
    np.testing.assert_allclose(loglik_matrix_fast([g], traj, cfg), ref, rtol=0, atol=1e-9)
    floor = np.log(cfg.noise / traj.n_movable)
    assert ref[-1, 0] > np.log(0.4) > floor + 3, ref[:, 0]


def _fruit(name, where, relation="ontop"):
    return Obj(name, "FOOD", "fruit", name.split("#")[0], ("sliceable",), relation=relation, container=where,
               states={"sliced": False})


def test_an_exists_sub_goals_states_are_those_of_every_subject_it_may_take():
    """∃x lemon (sliced, inside plate#0): the cost counts the cheapest lemon (the one beside the plate), but the
    human's planner may slice the other first; slicing it, and carrying it onto a location to slice it, are
    progress, and with two such sub-goals (plate#0, plate#1) the tie leaves neither in progress, so the put into
    plate#1 is not a slip."""
    from symbolic_fiser.inference.state_evidence import open_needs, state_act, state_put

    plate0 = Obj("plate#0", "THING", "ontop", "plate", ("has-inside",), relation="ontop", container="table")
    plate1 = Obj("plate#1", "THING", "ontop", "plate", ("has-inside",), relation="ontop", container="table")
    knife = Obj("knife#0", "TOOL", "misc", "knife", (), relation="ontop", container="countertop")
    w = scene(loc("table"), loc("countertop"), loc("shelf", inside=True), plate0, plate1, knife,
              _fruit("lemon#0", "table"), _fruit("lemon#1", "shelf", "inside"))

    def ex(target):
        return Subgoal("exists", "lemon", "inside", target, "plate", subject_states=(("sliced", True),))

    m = CostModel(w.with_human(at="shelf"))
    part = m.parts(goal(50, ex("plate#0")))[0]
    assert part.needed == ("lemon#0",) and set(part.candidates) == {"lemon#0", "lemon#1"}
    assert {n.obj for n in open_needs(part, m)} == {"lemon#0", "lemon#1"}
    actions = [pick("lemon#1", "shelf"), move("shelf", "countertop"),
               act("human-put-ontop-location", "lemon#1", "countertop"), pick("knife#0", "countertop"),
               act("human-slice-obj", "lemon#1", "knife#0", "countertop"),
               act("human-put-ontop-location", "knife#0", "countertop"), pick("lemon#1", "countertop"),
               move("countertop", "table"), act("human-put-inside-receptacle-at-location", "lemon#1", "plate#1", "table")]
    obs = observe(w.with_human(at="shelf"), actions)
    traj = Trajectory(obs)
    m4 = traj.models[4]
    assert state_act(m4.parts(goal(50, ex("plate#0")))[0], m4, actions[4]) > 0.5
    m0 = traj.models[0]
    assert state_put(m0.parts(goal(50, ex("plate#0")))[0], m0, actions[2], traj.states[2], 0.01) > 0.9
    g = goal(50, ex("plate#0"), ex("plate#1"))
    cfg = ModelConfig(cutoff=False)
    ref = loglik_matrix([g], traj, cfg)
    np.testing.assert_allclose(loglik_matrix_fast([g], traj, cfg), ref, rtol=0, atol=1e-9)
    assert ref[4, 0] > np.log(0.5) and ref[2, 0] > np.log(0.5)  # the slice and the put before it
    assert ref[-1, 0] > np.log(0.4), ref[:, 0]  # the put into plate#1 (the sub-goal the tie left open)


def test_a_forall_over_a_type_the_scene_lacks_holds():
    """Template 40's "forall x: book. inside(x, box#b)" in a scene without books is true (the benchmark's
    (forall (?x) (or (not (type-book ?x)) ...))): no cost, not the impossible 10**6 that made the true goal
    the cut-off's least likely; an ∃ over a missing type stays impossible."""
    w = _kitchen().with_human(at="table")
    m = CostModel(w)
    books = Subgoal("forall", "book", "inside", "sink", "sink")
    wet_books = Subgoal("forall", "book", None, None, None, subject_states=(("soaked", True),))
    some_book = Subgoal("exists", "book", "inside", "sink", "sink")
    assert m.parts(goal(40, books))[0].satisfied and m.parts(goal(40, wet_books))[0].satisfied
    assert m.plan_cost(goal(40, books, _clean("bowl"))) == m.plan_cost(goal(1, _clean("bowl")))
    assert not m.parts(goal(40, some_book))[0].satisfied and m.plan_cost(goal(40, some_book)) >= 10**6
