"""The engine (symbolic_fiser.engine), the task kinds (symbolic_fiser.tasks) and the engine's contract
(symbolic_fiser.engine_check): every task kind of the registry on real episodes, the expert's actions reach the
goal through the engine at their last step, one-shot = game, and each rule of the contract can fail."""
import json

import pytest

from symbolic_fiser import engine as E
from symbolic_fiser import tasks
from symbolic_fiser.kinds import KIND_NAMES
from symbolic_fiser.engine_check import EngineContractError, check_engine
from symbolic_fiser.episode import load_episode
from symbolic_fiser.evaluation.loop import simulate
from symbolic_fiser.game.env import GameEnv

from conftest import dev_files, full_dev_files, needs_dev, needs_full_dev


def _by_kind():
    out: dict[str, list] = {}
    for f in full_dev_files():
        out.setdefault(json.loads(f.read_bytes())["_meaning"][0], []).append(f)
    return out


# -- tasks ------------------------------------------------------------------------------------------------------
class _S:
    """A hand-made state with the engine's three questions."""

    def __init__(self, human=(), where=None, states=None):
        self.human = list(human)
        self._where = where or {}
        self._states = states or {}

    def where(self, o):
        return self._where.get(o)

    def has(self, o, key):
        return bool(self._states.get((o, key)))


def test_every_kind_is_built_by_one_factory_and_tests_its_goal():
    assert {k.name for k in tasks.GOAL_TESTS} == {"bring_me", "move_to", "change_state"}
    b = tasks.task_for(["bring_me", {"type": "apple"}, None], [["apple#0", None], ["apple#1", None]])
    assert isinstance(b, tasks.BringMe) and b.kind.name == "bring_me" and b.argument is None
    assert b.success_set == {"apple#0", "apple#1"}
    assert b.achieved(_S(human=["pear#0", "apple#1"])) and not b.achieved(_S(human=["pear#0"]))
    m = tasks.task_for(["move_to", {"type": "apple"}, "box#1"], [("apple#0", "box#1")])
    assert isinstance(m, tasks.MoveTo) and m.argument == "box#1" and m.has_destination
    assert m.achieved(_S(where={"apple#0": ("inside", "box#1")}))
    assert m.achieved(_S(where={"apple#0": ("ontop", "box#1")}))
    assert not m.achieved(_S(where={"apple#0": ("inside", "box#0")}, human=["apple#0"]))
    c = tasks.task_for(["change_state", {"type": "apple"}, "slice"], ["apple#0"])
    assert isinstance(c, tasks.ChangeState) and c.wanted == (("sliced", True),)
    assert c.achieved(_S(states={("apple#0", "sliced"): True})) and not c.achieved(_S())
    clean = tasks.task_for(["change_state", {}, "clean"], ["cup#0"])
    assert set(clean.wanted) == {("stained", False), ("dusty", False)}
    assert clean.achieved(_S()) and not clean.achieved(_S(states={("cup#0", "dusty"): True}))
    assert tasks.destination(["move_to", {}, "sink"]) == "sink" and tasks.destination(["change_state", {}, "soak"]) is None


def test_the_verbs_states_are_the_domains_table():
    table = tasks.task_states()
    assert {v: s for v, s in table.items() if len(s) == 1} == {
        "slice": (("sliced", True),), "open": (("open", True),), "toggle": (("toggled", True),),
        "heat": (("cooked", True),), "cool": (("frozen", True),), "soak": (("soaked", True),)}


@pytest.mark.parametrize("meaning,fragment", [
    (["fetch", {}, None], "expected one of"),
    (["change_state", {}, "paint"], "verb 'paint'"),
    (["move_to", {}, None], "without its argument"),
])
def test_unknown_kinds_and_verbs_are_errors(meaning, fragment):
    with pytest.raises(tasks.TaskError, match=fragment):
        tasks.task_for(meaning, ["x#0"])


def test_appliances_and_tools_come_from_the_domain():
    a = E.Appliances.load()
    assert a.types("heat") == {"microwave", "oven", "stove"} and a.types("slice") == {"knife"}
    assert a.at("stove") == (("heat", "ontop"),) and a.at("sink") == (("soak", "inside"),)
    assert "rag" in a.types("clean")


# -- the engine on real episodes: every kind -------------------------------------------------------------------
@needs_full_dev
def test_every_kind_the_expert_reaches_the_goal_at_its_last_step_through_the_engine():
    groups = _by_kind()
    assert set(groups) == set(KIND_NAMES)
    for kind, files in groups.items():
        for f in files:
            ep = load_episode(f)
            demo = list(ep.truth.demo_actions)
            out = simulate(ep, demo)
            assert out.success_step == len(demo), (f.name, kind, [(s.action, s.text) for s in out.rollout.steps])
            assert all(s.applied for s in out.rollout.steps), f.name
            # one step short of the plan is not the goal
            assert simulate(ep, demo[:-1]).success_step is None, f.name


@needs_full_dev
def test_check_engine_on_a_few_episodes_of_each_kind():
    for kind, files in _by_kind().items():
        for f in files[:4]:
            demo = list(load_episode(f).truth.demo_actions)
            r = check_engine(f, actions=demo)
            assert r.goal_step == len(demo), (kind, f.name)
            r = check_engine(f, seed=1, length=30)
            assert r.valid_checked > 0


@needs_dev
def test_check_engine_on_v2_bring_me_episodes():
    for f in dev_files()[::167]:
        demo = list(load_episode(f).truth.demo_actions)
        assert check_engine(f, actions=demo).goal_step == len(demo), f.name
        check_engine(f, seed=2, length=20)


def test_transition_is_pure_and_apply_changes_the_state():
    from symbolic_fiser.world import world_from_dict
    raw = _small()
    rules = E.Rules(world_from_dict(raw))
    s = rules.start()
    s1, step = rules.transition(s, "move to table")
    assert step.applied and s.at == "floor" and s1.at == "table"
    s2, step = rules.transition(s1, "pick up apple")
    assert step.applied and s2.holding == "apple#0" and s1.holding is None and s1.where("apple#0") == ("ontop", "table")
    s3, step = rules.transition(s2, "pick up knife")
    assert not step.applied and step.text == "You are not able to do so." and s3.key() == s2.key()
    assert rules.transition(s, "dance")[1].text == "I cannot understand."


def _small():
    loc = {"class": "LOCATION", "ability": ["has-ontop"], "states": {}}
    return {"floor": dict(loc, subclass="ontop", type="floor"), "table": dict(loc, subclass="ontop", type="table"),
            "apple#0": {"class": "FOOD", "subclass": "fruit", "type": "apple", "ability": ["sliceable"],
                        "ontop": "table", "states": {"sliced": False}},
            "knife#0": {"class": "TOOL", "subclass": "tool", "type": "knife", "ability": [], "ontop": "floor",
                        "states": {}}}


def test_slicing_follows_the_domains_knife():
    from symbolic_fiser.world import world_from_dict
    rules = E.Rules(world_from_dict(_small()))
    s = rules.start()
    for a in ("pick up knife", "move to table", "slice apple with knife"):
        assert rules.apply(s, a).applied, a
    assert s.has("apple#0", "sliced")
    none = E.Rules(world_from_dict(_small()), appliances=E.Appliances((("slice", "held", ("saw",)),)))
    s = none.start()
    steps = [none.apply(s, a) for a in ("pick up knife", "move to table", "slice apple with knife")]
    assert [st.applied for st in steps] == [True, True, False]


# -- the contract can fail ------------------------------------------------------------------------------------
@needs_full_dev
def test_each_rule_of_the_contract_can_fail(monkeypatch):
    f = _by_kind()["move_to"][0]
    demo = list(load_episode(f).truth.demo_actions)
    check_engine(f, actions=demo)  # holds as it is

    with monkeypatch.context() as m:  # a transition that writes through to its input
        m.setattr(E.Rules, "transition", lambda self, s, a: (s, self.apply(s, a)))
        with pytest.raises(EngineContractError, match="determinism"):
            check_engine(f, actions=demo)

    real_step = GameEnv.step

    def never_ends(self, action):
        ob, reward, done, info = real_step(self, action)
        self.terminated = False
        return ob, reward, done, info

    with monkeypatch.context() as m:
        m.setattr(GameEnv, "step", never_ends)
        with pytest.raises(EngineContractError, match="terminated exactly at the goal"):
            check_engine(f, actions=demo)

    with monkeypatch.context() as m:  # a one-shot judge that never sees the goal
        m.setattr(E, "replay", lambda rules, task, actions, limit=None: E.Replay([], None, rules.start()))
        with pytest.raises(EngineContractError, match="one-shot = game"):
            check_engine(f, actions=demo)

    real_valid = GameEnv._valid
    with monkeypatch.context() as m:  # a valid list that offers what the rules refuse
        m.setattr(GameEnv, "_valid", lambda self: real_valid(self) + ["give nothing to human"])
        with pytest.raises(EngineContractError, match="the valid list agrees with the rules"):
            check_engine(f, actions=demo)
