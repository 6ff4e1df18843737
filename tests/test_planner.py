import pytest

from symbolic_fiser.actions.robot import Simulator, parse_robot_action
from symbolic_fiser.demo.scene import thing
from symbolic_fiser.planning.bfs import (SEARCHES, expert_actions, handover_task, plan_handover, plan_lengths,
                                         search)
from conftest import needs_dev
from scenes import tiny_world


def test_closed_cabinet_bare_type():
    p = plan_handover(tiny_world(), ["apple#0"])
    assert p.actions == ["move to cabinet", "open cabinet", "pick up apple", "move to human", "give apple to human"]
    assert p.target == "apple#0"


def test_box_inside_closed_cabinet():
    p = plan_handover(tiny_world(), ["pencil#0"])
    assert p.actions == ["move to cabinet", "open cabinet", "open box 0", "pick up pencil from box 0",
                         "move to human", "give pencil to human"]


def test_object_on_a_location_with_index():
    p = plan_handover(tiny_world(), ["notebook#1"])
    assert p.actions == ["move to bed", "pick up notebook 1", "move to human", "give notebook 1 to human"]


def test_open_receptacle_and_open_location_need_no_opening():
    assert plan_handover(tiny_world(), ["pen#0"], robot_at=None).actions == [
        "move to floor", "pick up pen from box 1", "move to human", "give pen to human"]
    assert plan_handover(tiny_world(), ["milk#0"]).actions == [
        "move to refrigerator", "pick up milk", "move to human", "give milk to human"]


def test_receptacle_in_closed_cabinet_is_picked_whole():
    assert plan_handover(tiny_world(), ["box#0"]).actions == [
        "move to cabinet", "open cabinet", "pick up box 0", "move to human", "give box 0 to human"]


def test_robot_starts_on_the_floor_but_the_expert_moves_first():
    w = tiny_world()
    assert plan_handover(w, ["pen#0"]).actions == ["pick up pen from box 1", "move to human", "give pen to human"]
    assert expert_actions(w, "pen#0") == ["move to floor", "pick up pen from box 1", "move to human",
                                          "give pen to human"]
    assert expert_actions(w, "apple#0") == plan_handover(w, ["apple#0"]).actions
    assert plan_handover(w, ["pen#0", "notebook#1"]).target == "pen#0"


def test_shortest_member_of_the_set_wins_and_ties_keep_order():
    w = tiny_world()
    assert plan_handover(w, ["pencil#0", "apple#0", "notebook#1"]).target == "notebook#1"
    assert plan_handover(w, ["notebook#1", "notebook#0"]).target == "notebook#1"
    assert plan_handover(w, ["notebook#0", "notebook#1"]).target == "notebook#0"


def test_no_plan_cases():
    w = tiny_world()
    assert plan_handover(w, []) is None
    assert plan_handover(w, ["table"]) is None  # a location cannot be handed over
    with pytest.raises(ValueError, match="unknown object"):
        plan_handover(w, ["unicorn#0"])
    held = w.with_human(holding="notebook#1")
    assert plan_handover(held, ["notebook#1"]).actions == []
    # the benchmark's human can be handed a second thing
    assert plan_handover(held, ["notebook#0"]).actions[-1] == "give notebook 0 to human"


def test_start_holding_and_at_a_place():
    w = tiny_world()
    w2 = w.with_object(w["notebook#1"].placed(None, None))
    assert plan_handover(w2, ["notebook#1"], holding="notebook#1").actions == ["move to human",
                                                                               "give notebook 1 to human"]
    assert plan_handover(w, ["notebook#1"], robot_at="bed").actions == ["pick up notebook 1", "move to human",
                                                                        "give notebook 1 to human"]
    # holding something else: put it down first
    p = plan_handover(w2, ["notebook#0"], robot_at="bed", holding="notebook#1")
    assert p.actions == ["move to sofa", "put notebook 1 onto sofa", "pick up notebook 0", "move to human",
                         "give notebook 0 to human"]


def test_plan_lengths_and_every_plan_runs():
    w = tiny_world()
    lengths = plan_lengths(w, ["apple#0", "pencil#0", "notebook#1", "table"])
    assert lengths == {"apple#0": 5, "pencil#0": 6, "notebook#1": 4}
    sim = Simulator()
    for t in lengths:
        r = sim.run(sim.start(w), plan_handover(w, [t]).actions, [t])
        assert r.success_step == lengths[t]


def test_search_registry():
    task = handover_task(tiny_world(), "apple#0")
    assert "bfs" in SEARCHES
    assert [op.name for op in search(task, "bfs")][-1] == "give apple to human"
    with pytest.raises(ValueError, match="unknown search"):
        search(task, "astar-please")


def test_bare_type_becomes_indexed_when_a_second_one_appears():
    w = tiny_world(**{"apple#1": thing("FOOD", "fruit", "apple", "table")})
    assert plan_handover(w, ["apple#1"]).actions == ["move to table", "pick up apple 1", "move to human",
                                                     "give apple 1 to human"]


@needs_dev
def test_dev_plans_never_longer_than_demo_and_match_the_expert(dev_episodes):
    for ep in dev_episodes:
        w = ep.observation.world
        demo = list(ep.truth.demo_actions)
        p = plan_handover(w, ep.truth.meant)
        assert p is not None and len(p) <= len(demo), ep.id
        # for the expert's own object, expert_actions (the shortest plan from no location) is the demo
        given = parse_robot_action(demo[-1]).obj.resolve(w, demo[-1])
        assert expert_actions(w, given) == demo, ep.id


@needs_dev
def test_plan_lengths_equal_one_search_per_object(dev_episodes):
    for ep in dev_episodes[::60]:
        w = ep.observation.world
        names = list(w.objects)
        expected = {n: len(p) for n in names if (p := plan_handover(w, [n])) is not None}
        assert plan_lengths(w, names) == expected, ep.id
        assert plan_lengths(w, names, robot_at=None) == {
            n: len(p) for n in names if (p := plan_handover(w, [n], robot_at=None)) is not None}, ep.id
