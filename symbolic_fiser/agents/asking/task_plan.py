"""The robot's plan for one (object, argument) pair of a task of any kind: the game's action texts, from where it is.

A small local planner (the `plan` branch's task-level BFS can replace `plan_task`; the interface is the same:
a `RobotState` and a pair in, the action texts out, None when no plan exists):

* bring_me: `planning.bfs.plan_for` (the hand-over; unchanged);
* move_to (argument: the destination D): get the object (put down what the hands hold, go where it rests, open
  what is closed on the way, pick it up), go to D's location, open it (and D) if closed, put it into / onto D;
* change_state (argument: the verb): the verb's rule in ``domains/handmethat/robot_tasks.json``: the object
  rests directly where the verb needs it (moved there first when it does not: the rule's preferred place, else
  its own location when that serves), the place switched on, the tool in hand (a knife; the object's cleaner,
  soaked first when soakable), then the action.

The plan follows the benchmark expert's recipe (its ``expert_demonstration.py``) from the current state; it is
what the robot executes, and its length is what the asking robot's valuation weighs.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from ...actions.robot import HUMAN
from ...planning.bfs import plan_for
from ...world import World


@dataclass(frozen=True)
class RobotState:
    """What the robot knows of the game now: the world, where it stands, what it holds, and which places it
    switched off by using them (heating and soaking switch the appliance off in the game's planning state while
    its looks still print it toggled-on)."""

    world: World
    at: str | None
    holding: str | None
    off: frozenset = frozenset()


@lru_cache(maxsize=4)
def load_rules(domain_path: str | None = None) -> dict:
    from ...logic.domain import default_domain_path
    folder = Path(domain_path) if domain_path is not None else default_domain_path()
    path = folder / "robot_tasks.json"
    try:
        data = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as e:
        raise ValueError(f"{path}: cannot read the robot's task rules: {e}") from None
    return {k: v for k, v in data.items() if not k.startswith("_")}


def satisfied(world: World, kind: str, obj: str, argument: str | None, goal_state: str | None) -> bool:
    """Whether the pair's goal already holds in `world` (a rational human would not ask for it)."""
    if obj not in world:
        return False
    o = world[obj]
    if kind == "move_to":
        return o.container == argument and argument is not None
    if kind == "change_state":
        if argument == "clean":
            return not o.states.get("dusty") and not o.states.get("stained")
        return bool(o.states.get(goal_state)) if goal_state else False
    return False


class _Sketch:
    """A plan being written: the actions so far and the state they leave."""

    def __init__(self, s: RobotState):
        self.w, self.at, self.holding, self.off = s.world, s.at, s.holding, set(s.off)
        self.steps: list[str] = []

    def name(self, n: str) -> str:
        """An object as ``type k`` (the game reads it whatever else the scene holds; a bare type is read only
        when the whole scene, seen or not, has one of that type), a location by its name."""
        t, sep, k = n.partition("#")
        return f"{t} {k}" if sep else n

    def move(self, place: str) -> None:
        if self.at != place:
            self.steps.append(f"move to {place}")
            self.at = place

    def open(self, c: str) -> None:
        o = self.w[c]
        if o.openable and not o.is_open:
            self.steps.append(f"open {self.name(c)}")
            self.w = self.w.with_object(o.with_state("open", True))

    def free_hands(self) -> bool:
        """Put what it holds down where it stands (on the floor when it stands at no place that takes it)."""
        h = self.holding
        if h is None:
            return True
        if self.at is None or self.at == HUMAN or self.at not in self.w or not self.w[self.at].is_location:
            self.move("floor")
        return self.put(h, self.at)

    def fetch(self, x: str) -> bool:
        if self.holding == x:
            return True
        o = self.w[x]
        if not o.movable:
            return False
        if not self.free_hands():
            return False
        if o.container is None:  # the human holds it
            if self.w.human_holding != x:
                return False
            self.move(HUMAN)
            self.steps.append(f"take {self.name(x)} from human")
        else:
            loc = self.w.location_of(x)
            if loc is None:
                return False
            self.move(loc)
            self.open(loc)
            if o.container != loc:
                r = self.w[o.container]
                if r.container != loc:
                    return False
                self.open(r.name)
                self.steps.append(f"pick up {self.name(x)} from {self.name(r.name)}")
            else:
                self.steps.append(f"pick up {self.name(x)}")
        self.w = self.w.with_object(self.w[x].placed(None, None))
        self.holding = x
        return True

    def put(self, x: str, dest: str) -> bool:
        """Put the held `x` into / onto `dest` (a location or a receptacle resting directly at one)."""
        d = self.w[dest]
        if self.holding != x or dest == x:
            return False
        if d.is_location:
            self.move(dest)
            self.open(dest)
            rel = d.child_relation
        else:
            if not d.is_receptacle or self.w[x].is_receptacle or d.container is None:
                return False
            loc = d.container
            if loc not in self.w or not self.w[loc].is_location:
                return False
            self.move(loc)
            self.open(loc)
            self.open(dest)
            rel = "inside" if "has-inside" in d.abilities else "ontop" if "has-ontop" in d.abilities else None
        if rel is None:
            return False
        self.steps.append(f"put {self.name(x)} {'into' if rel == 'inside' else 'onto'} {self.name(dest)}")
        self.w = self.w.with_object(self.w[x].placed(rel, dest))
        self.holding = None
        return True

    def switch_on(self, place: str) -> None:
        o = self.w[place]
        if not o.states.get("toggled") or place in self.off:
            self.steps.append(f"toggle on {self.name(place)}")
            self.w = self.w.with_object(o.with_state("toggled", True))
            self.off.discard(place)


def _rests_well(w: World, x: str, rule: dict) -> str | None:
    """The location `x` rests directly at, when it serves the rule; else None."""
    o = w[x]
    loc = o.container
    if loc is None or loc not in w or not w[loc].is_location:
        return None
    return loc if _serves(w, loc, rule) and o.relation in _relations(w, loc, rule) else None


def _relations(w: World, loc: str, rule: dict) -> tuple[str, ...]:
    rel = rule.get("relation", "any")
    return ("inside", "ontop") if rel == "any" else (rel,)


def _serves(w: World, loc: str, rule: dict) -> bool:
    o = w[loc]
    types = rule.get("rest") or ()
    return (not types or o.type in types) and o.child_relation in _relations(w, loc, rule)


def _places(w: World, x: str, rule: dict) -> list[str]:
    """Where to put `x` down for the rule: its own location first when it serves, then the preferred places,
    then every other serving location (the world's order)."""
    own = w.location_of(x)
    prefer = [p for p in rule.get("prefer", ()) if p in w]
    out = [own] if own is not None else []
    out += prefer + list(w.locations)
    return [p for p in dict.fromkeys(out) if p in w and w[p].is_location and _serves(w, p, rule)]


def _tools(w: World, x: str, rule: dict) -> list[str] | None:
    """The tools the rule can use on `x` (None: the rule needs none)."""
    tool = rule.get("tool")
    if not tool:
        return None
    if "type" in tool:
        return list(w.of_type(tool["type"]))
    names = [a[:-len("-cleanable")] + "#0" for a in w[x].abilities if a.endswith("-cleanable")]
    return [n for n in names if n in w]


def _state_plan(s: RobotState, verb: str, x: str, rule: dict, tool: str | None, rules: dict) -> list[str] | None:
    sk = _Sketch(s)
    w = sk.w
    if x not in w:
        return None
    target_is_place = w[x].is_location
    place = x if target_is_place else _rests_well(w, x, rule)
    if place is None:  # move it where the rule wants it
        places = _places(w, x, rule)
        if not places or not (sk.fetch(x) and sk.put(x, places[0])):
            return None
        place = places[0]
    if tool is not None and sk.holding != tool:
        if not sk.fetch(tool):
            return None
        t = sk.w[tool]
        if "soakable" in t.abilities and not t.states.get("soaked"):
            soak = rules["soak"]
            sinks = [p for p in sk.w.locations if _serves(sk.w, p, soak)]
            if not sinks or not sk.put(tool, sinks[0]):
                return None
            sk.switch_on(sinks[0])
            sk.steps.append(soak["action"].format(x=sk.name(tool)))
            sk.off.add(sinks[0])
            sk.w = sk.w.with_object(sk.w[tool].with_state("soaked", True))
            if not sk.fetch(tool):
                return None
    sk.move(place)
    if rule.get("switched_on"):
        sk.switch_on(place)
    if rule.get("hands_empty") and not sk.free_hands():
        return None
    if not target_is_place:
        loc_obj = sk.w[place]
        if loc_obj.openable and not loc_obj.is_open and w[x].relation == "inside":
            sk.open(place)
    sk.steps.append(rule["action"].format(x=sk.name(x), tool=sk.name(tool) if tool else ""))
    return sk.steps


def plan_task(state: RobotState, kind: str, obj: str, argument: str | None, rules: dict | None = None) \
        -> list[str] | None:
    """The robot's plan for the pair (obj, argument) of a task of `kind` from `state`, or None when it has none."""
    w = state.world
    if obj not in w:
        return None
    if kind == "bring_me":
        plan = plan_for(w, obj, state.at, state.holding)
        return None if plan is None else list(plan.actions)
    if kind == "move_to":
        if argument is None or argument not in w or argument == obj or not w[obj].movable:
            return None
        sk = _Sketch(state)
        if not (sk.fetch(obj) and sk.put(obj, argument)):
            return None
        return sk.steps
    rules = rules if rules is not None else load_rules()
    rule = rules.get(argument or "")
    if rule is None or not any(a in w[obj].abilities for a in rule.get("needs", ())):
        return None
    tools = _tools(w, obj, rule)
    if tools is None:
        return _state_plan(state, argument, obj, rule, None, rules)
    if state.holding in tools:
        tools = [state.holding]
    best = None
    for t in tools:
        p = _state_plan(state, argument, obj, rule, t, rules)
        if p is not None and (best is None or len(p) < len(best)):
            best = p
    return best
