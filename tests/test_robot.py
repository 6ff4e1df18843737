import pytest

from symbolic_fiser.actions.robot import (RobotActionError, Simulator, parse_robot_action)
from conftest import needs_dev

NOT_ABLE = "You are not able to do so."
from scenes import tiny_world


# -- parsing ----------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("text,verb,obj,source,dest,rel", [
    ("move to cabinet", "move", "cabinet", None, None, None),
    ("move to human", "move", None, None, None, None),
    ("open box 0", "open", "box 0", None, None, None),
    ("close cabinet", "close", "cabinet", None, None, None),
    ("pick up newspaper", "pick", "newspaper", None, None, None),
    ("pick up tea_bag 2 from box 1", "pick", "tea_bag 2", "box 1", None, None),
    ("put notebook 1 into box 0", "put", "notebook 1", None, "box 0", "inside"),
    ("put apple onto table", "put", "apple", None, "table", "ontop"),
    ("give wreath to human", "give", "wreath", None, None, None),
    ("take cup 2 from human", "take", "cup 2", None, None, None),
    ("  Pick   up  notebook 1 ", "pick", "notebook 1", None, None, None),
])
def test_parse_readable_actions(text, verb, obj, source, dest, rel):
    a = parse_robot_action(text)
    assert a.verb == verb
    assert (str(a.obj) if a.obj else None) == obj
    assert (str(a.source) if a.source else None) == source
    assert (str(a.dest) if a.dest else None) == dest
    assert a.relation == rel


@pytest.mark.parametrize("text,fragment", [
    ("", "empty"),
    ("fly to the moon", "unknown verb 'fly'"),
    ("pick up", "malformed 'pick'"),
    ("give apple", "malformed 'give'"),
    ("move to", "malformed 'move'"),
    ("put apple in box 0", "malformed 'put'"),
    ("pick up notebook 1 2", "malformed 'pick'"),
])
def test_unreadable_actions_raise_clear_error(text, fragment):
    with pytest.raises(RobotActionError) as e:
        parse_robot_action(text)
    assert fragment in str(e.value) and repr(text) in str(e.value)


def test_non_string_action_is_an_error():
    with pytest.raises(RobotActionError, match="expected a string"):
        parse_robot_action(42)


def test_names_resolve_by_type_and_index():
    w = tiny_world()
    assert parse_robot_action("pick up apple").obj.resolve(w, "") == "apple#0"
    assert parse_robot_action("pick up apple 0").obj.resolve(w, "") == "apple#0"
    assert parse_robot_action("pick up notebook 1").obj.resolve(w, "") == "notebook#1"
    with pytest.raises(RobotActionError, match="2 objects of type notebook"):
        parse_robot_action("pick up notebook").obj.resolve(w, "pick up notebook")
    with pytest.raises(RobotActionError, match="no notebook 7"):
        parse_robot_action("pick up notebook 7").obj.resolve(w, "")
    with pytest.raises(RobotActionError, match="no banana"):
        parse_robot_action("pick up banana").obj.resolve(w, "")


# -- simulation -------------------------------------------------------------------------------------------------
def run(actions, targets=("apple#0",), world=None):
    sim = Simulator()
    return sim.run(sim.start(world or tiny_world()), actions, targets)


def test_robot_starts_on_the_floor_with_empty_hand():
    s = Simulator().start(tiny_world())
    assert s.robot_at == "floor" and s.holding is None
    r = run(["pick up notebook 1", "pick up pen from box 1", "move to floor", "move to human",
             "give pen to human"], targets=["pen#0"])
    assert [s.applied for s in r.steps] == [False, True, True, True, True]
    assert r.steps[0].message == NOT_ABLE and r.success_step == 5
    assert [s.message for s in r.steps[1:]] == ["You pick up the pen from the small red box (box 1) at the floor.",
                                                "You move from the floor to the floor.",
                                                "You move from the floor to the human.", "You give the pen to human."]
    nowhere = Simulator().start(tiny_world(), robot_at=None)
    r = Simulator().step(nowhere, "pick up pen from box 1")
    assert not r.applied and r.message == NOT_ABLE
    r = Simulator().step(nowhere, "move to bed")
    assert r.applied and r.message == "You move to the bed." and r.state.robot_at == "bed"


def test_closed_location_allows_only_opening_it():
    r = run(["move to cabinet", "pick up apple", "open box 0", "open cabinet", "pick up apple",
             "move to human", "give apple to human"])
    assert [s.applied for s in r.steps] == [True, False, False, True, True, True, True]
    assert r.steps[1].message == NOT_ABLE
    assert r.success_step == 7 and r.final.world.human_holding == "apple#0"


def test_pick_from_receptacle_needs_it_open_and_from():
    r = run(["move to cabinet", "open cabinet", "pick up pencil", "pick up pencil from box 0", "open box 0",
             "pick up pencil from box 0", "move to human", "give pencil to human"], targets=["pencil#0"])
    assert [s.applied for s in r.steps] == [True, True, False, False, True, True, True, True]
    assert r.success_step == 8


def test_pick_from_open_receptacle_without_opening():
    r = run(["move to floor", "pick up pen from box 1", "move to human", "give pen to human"], targets=["pen#0"])
    assert all(s.applied for s in r.steps) and r.success_step == 4


def test_robot_holds_at_most_one_thing():
    r = run(["move to bed", "pick up notebook 1", "move to sofa", "pick up notebook 0"])
    assert [s.applied for s in r.steps] == [True, True, True, False]
    assert r.final.holding == "notebook#1"


def test_give_needs_robot_at_human_and_holding():
    r = run(["move to bed", "give notebook 1 to human", "pick up notebook 1", "give notebook 1 to human",
             "move to human", "give notebook 0 to human", "give notebook 1 to human"], targets=["notebook#1"])
    assert [s.applied for s in r.steps] == [True, False, True, False, True, False, True]
    assert r.success_step == 7


def test_human_can_be_handed_several_things_and_robot_can_take_back():
    r = run(["move to bed", "pick up notebook 1", "move to human", "give notebook 1 to human", "move to sofa",
             "pick up notebook 0", "move to human", "give notebook 0 to human", "take notebook 1 from human",
             "take notebook 0 from human"], targets=["notebook#0"])
    assert [s.applied for s in r.steps] == [True] * 9 + [False]
    assert r.success_step == 8
    assert r.final.human_holds == ("notebook#0",) and r.final.holding == "notebook#1"
    assert r.final.world.human_holding == "notebook#0"


def test_receptacles_do_not_nest():
    r = run(["move to cabinet", "open cabinet", "pick up box 0", "move to floor", "put box 0 into box 1",
             "put box 0 onto floor", "pick up box 0 from floor", "pick up box 0"], targets=[])
    assert [s.applied for s in r.steps] == [True, True, True, True, False, True, False, True]
    assert r.steps[4].message == NOT_ABLE


def test_success_is_any_member_of_the_target_set():
    r = run(["move to bed", "pick up notebook 1", "move to human", "give notebook 1 to human"],
            targets=["notebook#0", "notebook#1"])
    assert r.success_step == 4
    r = run(["move to bed", "pick up notebook 1", "move to human", "give notebook 1 to human"],
            targets=["notebook#0"])
    assert r.success_step is None


def test_unreadable_or_inapplicable_action_changes_nothing_but_uses_a_step():
    sim = Simulator()
    s0 = sim.start(tiny_world())
    for text in ["dance wildly", "pick up notebook", "move to box 0", "look", "pick up banana"]:
        r = sim.step(s0, text)
        assert not r.applied and r.state is s0, text
    r = run(["dance", "move to bed", "pick up notebook 1", "move to human", "give notebook 1 to human"],
            targets=["notebook#1"])
    assert r.success_step == 5 and not r.succeeded_within(4) and r.succeeded_within(5)


def test_put_into_and_onto():
    r = run(["move to bed", "pick up notebook 1", "move to floor", "put notebook 1 onto box 1",
             "put notebook 1 into box 1", "pick up notebook 1 from box 1", "put notebook 1 onto floor"],
            targets=[])
    assert [s.applied for s in r.steps] == [True, True, True, False, True, True, True]
    w = r.final.world
    assert w.is_ontop("notebook#1", "floor") and r.final.holding is None


def test_limit_stops_execution():
    r = Simulator().run(Simulator().start(tiny_world()), ["look"] * 50, limit=40)
    assert len(r.steps) == 40


@needs_dev
def test_every_dev_demo_succeeds_in_the_simulator(dev_episodes):
    sim = Simulator()
    for ep in dev_episodes:
        r = sim.run(sim.start(ep.observation.world), ep.truth.demo_actions, ep.truth.meant)
        assert all(s.applied for s in r.steps), (ep.id, [(s.text, s.message) for s in r.steps])
        assert r.succeeded_within(len(ep.truth.demo_actions)), ep.id
