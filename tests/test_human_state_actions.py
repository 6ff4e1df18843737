"""Issue 24, point 1: every human action of the benchmark's domain loads, applies and undoes; every file of
hmt-full-dev loads."""
import json

import pytest

from symbolic_fiser.actions.human import ACTION_NAMES, STATE_EFFECTS, ActionError, HumanAction
from symbolic_fiser.episode import EpisodeError, episode_from_dict, load_episode
from symbolic_fiser.world import make_obj, World
from conftest import full_dev_files, needs_full_dev

#: one example of every human action name of the benchmark's domain.pddl, with its arguments after "h"
EXAMPLES = {
    "human-move": ("floor", "sink"),
    "human-pick-up-at-location": ("apple#0", "sink"),
    "human-pick-up-from-receptacle-at-location": ("apple#0", "bowl#0", "sink"),
    "human-put-inside-location": ("apple#0", "sink"),
    "human-put-ontop-location": ("apple#0", "countertop"),
    "human-put-inside-receptacle-at-location": ("apple#0", "bowl#0", "sink"),
    "human-put-ontop-receptacle-at-location": ("apple#0", "tray#0", "sink"),
    "human-open-location": ("microwave",),
    "human-close-location": ("microwave",),
    "human-open-receptacle-at-location": ("box#0", "sink"),
    "human-close-receptacle-at-location": ("box#0", "sink"),
    "human-toggle-on-location": ("sink",),
    "human-toggle-off-location": ("sink",),
    "human-toggle-on-movable-at-location": ("printer#0", "table"),
    "human-toggle-off-movable-at-location": ("printer#0", "table"),
    "human-heat-obj": ("apple#0", "microwave"),
    "human-cool-obj": ("apple#0", "refrigerator"),
    "human-slice-obj": ("apple#0", "knife#0", "countertop"),
    "human-soak-obj": ("rag#0", "sink"),
    "human-clean-obj-at-location": ("shirt#0", "rag#0", "bed"),
    "human-clean-location": ("rag#0", "floor"),
}


def test_every_benchmark_action_name_has_an_example():
    assert set(EXAMPLES) == set(ACTION_NAMES)


@pytest.mark.parametrize("name", sorted(EXAMPLES))
def test_every_human_action_reads_and_round_trips(name):
    a = HumanAction.from_dict({"name": name, "arguments": ["h", *EXAMPLES[name]]})
    assert a.to_dict() == {"name": name, "arguments": ["h", *EXAMPLES[name]]}
    assert HumanAction.from_dict(a.to_dict()) == a


def _kitchen() -> World:
    objs = [
        make_obj("sink", "LOCATION", "inside", "sink", ("has-inside", "toggleable"), None, None,
                 {"toggled": True, "dusty": False, "stained": False}),
        make_obj("microwave", "LOCATION", "inside", "microwave", ("has-inside", "openable", "toggleable"), None,
                 None, {"open": True, "toggled": True, "dusty": False, "stained": False}),
        make_obj("countertop", "LOCATION", "ontop", "countertop", ("has-ontop",), None, None,
                 {"dusty": False, "stained": False}),
        make_obj("apple#0", "FOOD", "fruit", "apple", ("cookable", "freezable", "sliceable"), "inside", "microwave",
                 {"cooked": False, "frozen": True, "sliced": False}),
        make_obj("rag#0", "TOOL", "piece_of_cloth", "rag", ("soakable",), "inside", "sink", {"soaked": False}),
    ]
    return World({o.name: o for o in objs}, human_at="microwave")


def test_heat_sets_cooked_unfreezes_and_switches_the_appliance_off_and_undo_restores():
    w = _kitchen()
    a = HumanAction.from_dict({"name": "human-heat-obj", "arguments": ["h", "apple#0", "microwave"]})
    after = a.apply(w)
    assert after["apple#0"].states["cooked"] is True and after["apple#0"].states["frozen"] is False
    assert after["microwave"].states["toggled"] is False
    back = a.undo(after)
    assert back["apple#0"].states["cooked"] is False and back["microwave"].states["toggled"] is True


def test_soak_and_its_undo():
    w = _kitchen()
    a = HumanAction.from_dict({"name": "human-soak-obj", "arguments": ["h", "rag#0", "sink"]})
    after = a.apply(w)
    assert after["rag#0"].states["soaked"] is True and after["sink"].states["toggled"] is False
    assert a.undo(after) == w


def test_toggle_on_a_location_and_its_undo():
    w = _kitchen()
    a = HumanAction.from_dict({"name": "human-toggle-off-location", "arguments": ["h", "sink"]})
    after = a.apply(w)
    assert after["sink"].states["toggled"] is False
    assert a.undo(after) == w


def test_unknown_action_is_a_located_error():
    raw = {"current_object_dict": {"floor": {"class": "LOCATION", "subclass": "ontop", "type": "floor",
                                             "ability": [], "states": {}}},
           "action_list": [{"name": "human-fly", "arguments": ["h", "floor"]}],
           "task_description": "Human stops and says, 'Hand me that.'"}
    with pytest.raises(EpisodeError) as e:
        episode_from_dict(raw, path="x.json")
    assert "action_list[0]" in str(e.value) and "human-fly" in str(e.value)


@needs_full_dev
def test_every_full_dev_file_loads_and_its_narration_is_the_benchmarks():
    files = full_dev_files()
    kinds = set()
    verbs = set()
    for f in files:
        ep = load_episode(f)
        kinds.add(ep.truth.kind)
        verbs.update(a.verb for a in ep.observation.actions)
        lines = [l for l in json.load(open(f))["task_description"].split("\n")
                 if l.startswith("Human ") and not l.startswith("Human stops")]
        narr = [a.narration() for a in ep.observation.actions]
        assert lines[-len(narr):] == narr, f.name
        assert ep.truth.meant_pairs and {n for n, _ in ep.truth.meant_pairs} == set(ep.truth.meant)
        # the rewound world puts every object where the file's initial world has it
        iw, w = ep.truth.initial_world, ep.observation.initial_world
        assert all((o.relation, o.container) == (iw[o.name].relation, iw[o.name].container) for o in w), f.name
    assert kinds == {"bring_me", "move_to", "change_state"}
    assert {"slice", "soak", "clean", "toggle_on"} <= verbs
