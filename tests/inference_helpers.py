"""Tiny hand-made scenes and goals for plan-recognition tests."""
from __future__ import annotations

from dataclasses import dataclass

from symbolic_fiser.actions.human import HumanAction
from symbolic_fiser.episode import Observation
from symbolic_fiser.logic.subgoal import Subgoal
from symbolic_fiser.world import Obj, World

ONTOP = ("has-ontop",)
INSIDE = ("has-inside", "openable")


@dataclass(frozen=True)
class Goal:
    template_id: int
    subgoals: tuple
    key: str
    name: str = ""


def goal(tid: int, *subs: Subgoal) -> Goal:
    return Goal(tid, tuple(subs), f"{tid}: " + " & ".join(f"{s.subject_type}->{s.target or s.target_type}"
                                                         for s in subs))


def allin(t, target, rel="ontop"):
    return Subgoal("forall", t, rel, target, target.split("#")[0])


def loc(name, inside=False, open_=True):
    if inside:
        return Obj(name, "LOCATION", "inside", name, INSIDE, states={"open": open_})
    return Obj(name, "LOCATION", "ontop", name, ONTOP, states={})


def thing(name, where, rel="ontop", cls="THING", subclass="misc"):
    t = name.split("#")[0]
    return Obj(name, cls, subclass, t, (), relation=rel, container=where, states={})


def scene(*objs) -> World:
    return World({o.name: o for o in objs})


def act(name, *args) -> HumanAction:
    return HumanAction.from_dict({"name": name, "arguments": ["h", *args]})


def move(a, b):
    return act("human-move", a, b)


def pick(x, at):
    return act("human-pick-up-at-location", x, at)


def put_on(x, at):
    return act("human-put-ontop-location", x, at)


def put_in(x, at):
    return act("human-put-inside-location", x, at)


def observe(initial: World, actions) -> Observation:
    """The observation after `actions` from `initial` (the human starts at the first action's location)."""
    w = initial.with_human(at=actions[0].location)
    for a in actions:
        w = a.apply(w)
    return Observation("handmade", w, tuple(actions), "Give me that.")


def house() -> World:
    """floor, table, shelf, cabinet (closed); 3 books on the floor, 2 cups on the table, 2 pens on the table."""
    return scene(loc("floor"), loc("table"), loc("shelf"), loc("cabinet", inside=True, open_=False),
                 thing("book#0", "floor"), thing("book#1", "floor"), thing("book#2", "floor"),
                 thing("cup#0", "table"), thing("cup#1", "table"),
                 thing("pen#0", "table"), thing("pen#1", "table"))
