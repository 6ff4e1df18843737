"""Malformed episode files raise EpisodeError naming the file and the field; the Observation holds no truth."""
import copy
import gc
import json
import types

import pytest

from symbolic_fiser.demo import embedded_episodes
from symbolic_fiser.episode import EpisodeError, GroundTruth, Observation, load_episode
from conftest import dev_files

DEMO = embedded_episodes()[0]


def _raw():
    return json.loads(DEMO.read_text())


def _write(tmp_path, raw, name="ep.json"):
    p = tmp_path / name
    p.write_text(json.dumps(raw))
    return p


def _error(tmp_path, raw) -> EpisodeError:
    p = _write(tmp_path, raw)
    with pytest.raises(EpisodeError) as e:
        load_episode(p)
    assert str(p) in str(e.value) and e.value.path == str(p)
    return e.value


def test_bad_json(tmp_path):
    p = tmp_path / "broken.json"
    p.write_text('{"goal_idx": 2,,}')
    with pytest.raises(EpisodeError) as e:
        load_episode(p)
    assert e.value.field == "<json>" and "broken.json" in str(e.value) and "line 1" in str(e.value)


def test_missing_file(tmp_path):
    with pytest.raises(EpisodeError) as e:
        load_episode(tmp_path / "nope.json")
    assert e.value.field == "<file>"


def test_not_an_object(tmp_path):
    assert _error(tmp_path, [1, 2]).field == "<root>"


@pytest.mark.parametrize("key", ["current_object_dict", "action_list", "task_description"])
def test_missing_field(tmp_path, key):
    raw = _raw()
    del raw[key]
    e = _error(tmp_path, raw)
    assert e.field == key and "missing" in str(e)


@pytest.mark.parametrize("key,value", [("action_list", "move"), ("current_object_dict", []),
                                       ("task_description", 7), ("level", "two"), ("goal_idx", True),
                                       ("demo_actions", [1, 2])])
def test_ill_typed_field(tmp_path, key, value):
    raw = _raw()
    raw[key] = value
    assert _error(tmp_path, raw).field == key


def test_ill_typed_object_field(tmp_path):
    raw = _raw()
    raw["current_object_dict"]["notebook#0"]["type"] = 3
    assert _error(tmp_path, raw).field == "current_object_dict.notebook#0.type"


def test_unknown_container(tmp_path):
    raw = _raw()
    raw["current_object_dict"]["notebook#0"] = {**raw["current_object_dict"]["notebook#0"]}
    raw["current_object_dict"]["notebook#0"].pop("ontop", None)
    raw["current_object_dict"]["notebook#0"]["inside"] = "wardrobe#9"
    e = _error(tmp_path, raw)
    assert e.field == "current_object_dict.notebook#0.inside" and "wardrobe#9" in str(e)


def test_containment_cycle(tmp_path):
    raw = _raw()
    objs = raw["current_object_dict"]
    for a, b in (("box#0", "package#0"), ("package#0", "box#0")):
        objs[a].pop("ontop", None)
        objs[a].pop("inside", None)
        objs[a]["inside"] = b
    e = _error(tmp_path, raw)
    assert "cycle" in str(e) and e.field.startswith("current_object_dict.")


def test_bad_action(tmp_path):
    raw = _raw()
    raw["action_list"][1] = {"name": "human-fly", "arguments": ["h"]}
    assert _error(tmp_path, raw).field == "action_list[1]"
    raw = _raw()
    raw["action_list"][0]["arguments"][2] = "attic"
    assert _error(tmp_path, raw).field == "action_list[0]"


def test_no_sentence(tmp_path):
    raw = _raw()
    raw["task_description"] = "Human moves to the bed."
    assert _error(tmp_path, raw).field == "task_description"


# -- the observation holds no truth -----------------------------------------------------------------------------
def _reachable(root):
    """Every object reachable from `root` through gc referents (not through classes, modules or functions)."""
    seen, stack, out = set(), [root], []
    skip = (type, types.ModuleType, types.FunctionType, types.BuiltinFunctionType, types.MethodType)
    while stack:
        obj = stack.pop()
        if id(obj) in seen or isinstance(obj, skip):
            continue
        seen.add(id(obj))
        out.append(obj)
        stack.extend(gc.get_referents(obj))
    return out


def _truth_values(raw):
    hidden = {k: v for k, v in raw.items() if k not in ("current_object_dict", "action_list", "task_description")}
    strings = {raw["_goal"], raw["_subgoal"], *raw["demo_actions"]}
    return hidden, strings


@pytest.mark.parametrize("path", embedded_episodes() + dev_files()[::200], ids=lambda p: p.name)
def test_observation_holds_no_truth(path):
    ep = load_episode(path)
    obs = ep.observation
    assert isinstance(obs, Observation)
    _ = obs.initial_world  # cached views must not leak either
    raw = json.loads(path.read_text())
    hidden, strings = _truth_values(raw)
    structured = [raw["_meaning"], raw["utterance"], raw["_rsa_meaning"], raw["initial_object_dict"],
                  raw["_objects_in_meaning"], raw["_useful_objects"], raw["_possible_solution"]]
    truth_ids = {id(ep.truth)} | {id(v) for v in vars(ep.truth).values() if not isinstance(v, (int, str))}
    for obj in _reachable(obs):
        assert not isinstance(obj, GroundTruth)
        assert id(obj) not in truth_ids, type(obj)
        if isinstance(obj, str):
            assert obj not in strings, obj
        if isinstance(obj, dict):
            assert not ({"_goal", "demo_actions", "initial_object_dict", "level"} & set(obj)), list(obj)[:5]
        if isinstance(obj, (list, dict)) and obj:
            assert all(obj != s for s in structured), obj


def test_leak_detector_would_catch_a_leak():
    """The walk above is not vacuous: planting truth in an observation is found."""
    ep = load_episode(DEMO)
    leaky = Observation(ep.observation.episode_id, ep.observation.world, ep.observation.actions,
                        ep.observation.sentence)
    object.__setattr__(leaky, "__dict__", {**leaky.__dict__, "hint": ep.truth})
    assert any(isinstance(o, GroundTruth) for o in _reachable(leaky))
    leaky2 = copy.copy(ep.observation)
    object.__setattr__(leaky2, "sentence", json.loads(DEMO.read_text())["_goal"])
    _, strings = _truth_values(json.loads(DEMO.read_text()))
    assert any(isinstance(o, str) and o in strings for o in _reachable(leaky2))


@pytest.mark.parametrize("mutate,field,fragment", [
    (lambda o: o["notebook#0"].update({"class": "ANIMAL"}), "current_object_dict.notebook#0.class", "ANIMAL"),
    (lambda o: o["notebook#0"].update({"ability": "x"}), "current_object_dict.notebook#0.ability", "list"),
    (lambda o: o["notebook#0"].update({"states": []}), "current_object_dict.notebook#0.states", "object"),
    (lambda o: o["notebook#0"].update({"inside": "box#0"}), "current_object_dict.notebook#0", "both"),
    (lambda o: o["notebook#0"].update({"ontop": 5}), "current_object_dict.notebook#0.ontop", "container name"),
    (lambda o: o["bed"].update({"ontop": "floor"}), "current_object_dict.bed.ontop", "location cannot"),
    (lambda o: o["sock#0"].update({"ontop": "apple#0"}), "current_object_dict.sock#0.ontop", "not a receptacle"),
    (lambda o: o.update({"sock#0": 3}), "current_object_dict.sock#0", "expected an object"),
])
def test_ill_formed_objects(tmp_path, mutate, field, fragment):
    raw = _raw()
    mutate(raw["current_object_dict"])
    e = _error(tmp_path, raw)
    assert e.field == field and fragment in str(e)


def test_fast_objects_equal_dataclass_objects():
    from symbolic_fiser.world import Obj, obj_from_dict
    raw = _raw()["current_object_dict"]
    for name, d in raw.items():
        fast = obj_from_dict(name, d)
        rel = "inside" if "inside" in d else "ontop" if "ontop" in d else None
        slow = Obj(name, d["class"], d["subclass"], d["type"], tuple(d["ability"]), rel, d.get(rel),
                   dict(d["states"]))
        assert fast == slow and repr(fast) == repr(slow)
        assert fast.states is not d["states"]
    with pytest.raises(AttributeError):
        fast.name = "x"


def test_absent_ability_and_states_are_allowed(tmp_path):
    raw = _raw()
    del raw["current_object_dict"]["sock#0"]["ability"]
    del raw["current_object_dict"]["sock#0"]["states"]
    ep = load_episode(_write(tmp_path, raw))
    sock = ep.observation.world["sock#0"]
    assert sock.abilities == () and dict(sock.states) == {}
