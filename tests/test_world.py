"""Issue 2, point 2: the world's queries and its cheap immutable stepping."""
import pytest

from symbolic_fiser.demo.scene import thing
from scenes import tiny_world


def test_containment_queries():
    w = tiny_world()
    assert w.location_of("pencil#0") == "cabinet"
    assert w.location_of("cabinet") == "cabinet"
    assert w.chain("pencil#0") == ["box#0", "cabinet"]
    assert w.chain("notebook#1") == ["bed"]
    assert sorted(w.contents("cabinet")) == ["apple#0", "box#0"]
    assert w.contents("box#0") == ["pencil#0"]
    assert w.contents("table") == []
    assert w.is_inside("pencil#0", "box#0") and not w.is_ontop("pencil#0", "box#0")
    assert w.is_ontop("notebook#1", "bed")


def test_taxonomy_queries():
    w = tiny_world()
    assert sorted(w.of_type("notebook")) == ["notebook#0", "notebook#1"]
    assert sorted(w.of_subclass("writing_tool")) == ["pen#0", "pencil#0"]
    assert sorted(w.of_class("FOOD")) == ["apple#0", "milk#0"]
    assert len(w.of_class("LOCATION")) == 16 == len(w.locations)
    assert {"notebook", "box", "cabinet"} <= w.types_present()
    assert w.type_is_unique("apple") and not w.type_is_unique("notebook")
    assert w.display_name("apple#0") == "apple" and w.display_name("notebook#1") == "notebook 1"
    assert w.display_name("cabinet") == "cabinet"


def test_object_properties_and_states():
    w = tiny_world()
    cab, box, bed = w["cabinet"], w["box#0"], w["bed"]
    assert cab.is_location and cab.openable and not cab.is_open and cab.child_relation == "inside"
    assert bed.child_relation == "ontop" and not bed.openable
    assert box.is_receptacle and box.movable and box.openable and box.index == 0
    assert w["notebook#1"].index == 1 and w["notebook#1"].states["soaked"] is False
    assert cab.with_state("open", True).is_open and not cab.is_open


def test_stepping_is_immutable_and_shares_unchanged_objects():
    w = tiny_world()
    moved = w["notebook#1"].placed("inside", "box#1")
    w2 = w.with_object(moved)
    assert w["notebook#1"].container == "bed" and w2["notebook#1"].container == "box#1"
    assert w2["apple#0"] is w["apple#0"]
    assert "notebook#1" in w2.contents("box#1") and "notebook#1" not in w.contents("box#1")
    w3 = w2.with_human(at="table", holding="apple#0")
    assert (w3.human_at, w3.human_holding) == ("table", "apple#0") and w2.human_holding is None
    assert w3.objects is w2.objects  # moving the human copies nothing
    assert w != w2 and w == tiny_world()
    with pytest.raises(TypeError):
        hash(w)
    with pytest.raises(AttributeError):
        w["apple#0"].container = "table"


def test_new_type_changes_display_names():
    w = tiny_world(**{"apple#1": thing("FOOD", "fruit", "apple", "table")})
    assert w.display_name("apple#0") == "apple 0"
