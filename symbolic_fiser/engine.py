"""The robot's world engine: the benchmark's rules in one place (its ``robot_domain.pddl`` and ``robot_actions.py``,
as its ``HMTEnv.interact`` reads an action text), for the game (`game.GameEnv`: rewards and texts around it) and
the one-shot evaluation (`replay`: the first step at which the task's goal holds).

``rules = Rules(world)``; ``state = rules.start()``; ``step = rules.apply(state, "pick up apple 0")`` (changes
`state`; `transition` is the pure form). A `Step` has the benchmark's result text (before the wrapper's
cleaning), whether the action was carried out, and what changed (for the texts' caches).

The benchmark keeps two states that can disagree, and so does `State`:
- the *planning* state (its STRIPS state: the shown states plus ``diverged``, and where things are): the actions'
  preconditions and the goal are read from it (`State.has`);
- the *object dictionary* (``shown``): the looks and the valid-action list are printed from it.
They part where the benchmark's effects differ: heating un-toggles the appliance and soaking un-toggles the sink
in the planning state only; cleaning an object clears ``stained`` there only.

Which types are appliances and tools is the domain's data (``appliances.txt``): `Appliances`.
"""
from __future__ import annotations

from bisect import insort
from collections import Counter
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Iterable, Mapping

from .game import texts as T
from .world import World

_LOC, _REC = "LOCATION", "RECEPTACLE"
H = T.HUMAN
#: where the robot starts (the benchmark's initial state has ``(robot-at r floor)``)
START = "floor"
#: what the step that reaches the goal earns on top of its cost (the benchmark's reward; no other step earns)
GOAL_REWARD = 100
#: results of an action the game did not carry out
NOT_DONE = (T.CANNOT, T.NOT_ABLE)


# -- the domain's appliances and tools ------------------------------------------------------------------------------
@dataclass(frozen=True)
class Appliances:
    """The domain's ``appliances.txt``: for heat / cool / soak the location types that do it and how the object
    rests there; for slice / clean the tool types (held)."""

    rows: tuple[tuple[str, str, tuple[str, ...]], ...]

    def types(self, verb: str) -> frozenset[str]:
        return frozenset(t for v, _, ts in self.rows if v == verb for t in ts)

    def at(self, location_type: str) -> tuple[tuple[str, str], ...]:
        """(verb, relation) of the appliance verbs done at a location of this type."""
        return tuple((v, r) for v, r, ts in self.rows if r != "held" and location_type in ts)

    @staticmethod
    def load(path: str | Path | None = None) -> "Appliances":
        if path is None:
            from .logic.domain import default_domain_path
            path = default_domain_path() / "appliances.txt"
        return _read_appliances(str(path))


@lru_cache(maxsize=4)
def _read_appliances(path: str) -> Appliances:
    rows = []
    for i, line in enumerate(Path(path).read_text().splitlines(), 1):
        words = line.split("#", 1)[0].split()
        if not words:
            continue
        if len(words) < 3 or words[1] not in ("inside", "ontop", "held"):
            raise ValueError(f"{path}:{i}:1: expected: verb inside|ontop|held type [type ...]")
        rows.append((words[0], words[1], tuple(words[2:])))
    return Appliances(tuple(rows))


@dataclass(frozen=True)
class _ApplianceVerb:
    """heat / cool / soak: the object's ability, where it must rest at the appliance (None: in or on it), whether
    the robot's hand must be empty, the effects (in the benchmark's order), and whether the appliance is
    un-toggled (in the planning state only: the benchmark's quirk)."""

    ability: str
    placed: str | None
    empty_hand: bool
    effects: tuple[tuple[str, bool], ...]
    untoggles: bool


APPLIANCE_VERBS: Mapping[str, _ApplianceVerb] = {
    "heat": _ApplianceVerb("cookable", None, True, (("cooked", True), ("frozen", False)), True),
    "cool": _ApplianceVerb("freezable", "inside", True, (("cooked", False), ("frozen", True)), False),
    "soak": _ApplianceVerb("soakable", "inside", False, (("soaked", True),), True),
}


# -- state and step -------------------------------------------------------------------------------------------------
@dataclass
class State:
    """The robot's place and hand, what the human holds, where things are, and the two states of the objects.
    `shown[o]` is shared with the episode's start until `own` says it was copied (copy on write)."""

    shown: dict
    where_: dict
    kids: dict
    at: str = START
    holding: str | None = None
    human: list = field(default_factory=list)
    own: set = field(default_factory=set)
    diverged: dict = field(default_factory=dict)

    def where(self, o: str) -> tuple[str, str] | None:
        """(relation, container) of `o`, or None (held, given, or a location)."""
        return self.where_.get(o)

    def has(self, o: str, key: str) -> bool:
        """A state in the planning state (false for the human, and for states an object does not have)."""
        if o == H:
            return False
        v = self.diverged.get((o, key))
        return bool(self.shown[o].get(key)) if v is None else v

    def copy(self) -> "State":
        # `own` starts empty: the copy shares every states dict and copies one on its first change
        return State(dict(self.shown), dict(self.where_), {k: list(v) for k, v in self.kids.items()}, self.at,
                     self.holding, list(self.human), set(), dict(self.diverged))

    def key(self) -> tuple:
        """Everything the rules read, as a comparable value (for determinism checks)."""
        return (self.at, self.holding, tuple(self.human), tuple(sorted(self.where_.items())),
                tuple(sorted((o, tuple(sorted(st.items()))) for o, st in self.shown.items())),
                tuple(sorted(self.diverged.items())))


@dataclass(frozen=True)
class Step:
    """One action's result: the benchmark's result text (raw), whether it was carried out, and for the texts'
    caches `changed`: None when no look changes at the robot's place, else the objects whose states changed."""

    action: str
    text: str
    applied: bool
    changed: tuple[str, ...] | None = None


# -- the rules ------------------------------------------------------------------------------------------------------
class Rules:
    """The benchmark's robot domain over one scene (`world`, as the episode starts): the fixed tables, `start`,
    and `apply` (one action text, the benchmark's parser and preconditions and effects)."""

    def __init__(self, world: World, appliances: Appliances | None = None):
        self.appliances = appliances or Appliances.load()
        self._heat = {v: self.appliances.types(v) for v in APPLIANCE_VERBS}
        self.knives = self.appliances.types("slice")
        self.cleaning_tools = self.appliances.types("clean")
        objs = list(world)
        self.world = world
        self.order = {o.name: i for i, o in enumerate(objs)}
        self.cls = {o.name: o.cls for o in objs}
        self.type = {o.name: o.type for o in objs}
        self.abil = {o.name: o.abilities for o in objs}
        self.cls[H], self.type[H], self.abil[H] = "HUMAN", "human", ()
        self.names = Names(objs)
        self.locations = [H] + [o.name for o in objs if o.cls == _LOC]
        self.states0 = {o.name: o.states for o in objs}  # read-only: a state copies on first change
        self.where0 = {o.name: (o.relation, o.container) for o in objs if o.relation is not None}
        kids0: dict[tuple[str, str], list[str]] = {}
        for n, w in self.where0.items():
            kids0.setdefault(w, []).append(n)  # in scene order
        self.kids0 = kids0

    def start(self) -> State:
        """The state as the episode starts: the robot on the floor, empty-handed; the human holds nothing."""
        return State(dict(self.states0), dict(self.where0), {k: list(v) for k, v in self.kids0.items()})

    def transition(self, state: State, action: str) -> tuple[State, Step]:
        """The pure form of `apply`: a new state, `state` unchanged."""
        new = state.copy()
        return new, self.apply(new, action)

    # -- the parser (the benchmark's `HMTEnv.interact`) ------------------------------------------------------------
    def apply(self, s: State, action: str) -> Step:
        """Carry out one action text on `s` (changed in place)."""
        text, changed = self._interact(s, action)
        return Step(action, text, text not in NOT_DONE, changed)

    def _interact(self, s: State, action: str):
        for a, b in ((".", " "), (",", " "), (" # ", "#"), (" 0", "#0"), (" 1", "#1"), (" 2", "#2"),
                     (" 3", "#3"), (" _ ", "_")):
            action = action.replace(a, b)
        words = action.lower().split()
        if not words:
            return T.CANNOT, None
        abbr = self.names.abbr
        words = [abbr(w) if "#" not in w else w for w in words]
        known, cls = self.order, self.cls
        verb, last = words[0], words[-1]
        if verb == "move":
            if len(words) >= 3:
                if last in known:
                    return self._move(s, last)
                if last == "human":
                    return self._move(s, H)
            return T.CANNOT, None
        if verb == "pick" and "from" not in words:
            if len(words) >= 3 and last in known:
                return self._pick(s, last)
            return T.CANNOT, None
        if verb == "pick":
            i = words.index("from")
            former, latter = words[:i], words[i:]
            if len(former) >= 3 and len(latter) >= 2 and former[-1] in known and latter[-1] in known:
                return self._pick_from(s, former[-1], latter[-1])
            return T.CANNOT, None
        if verb == "put" and ("into" in words or "onto" in words):
            rel = "inside" if "into" in words else "ontop"
            i = words.index("into" if rel == "inside" else "onto")
            obj, dest = words[:i][-1], words[-1]
            if len(words[i:]) >= 2 and obj in known and dest in known:
                if cls[dest] == _LOC:
                    return self._put_loc(s, obj, dest, rel)
                if cls[dest] == _REC:
                    return self._put_rec(s, obj, dest, rel)
            return T.CANNOT, None
        if verb == "take" and "from" in words:
            former = words[:words.index("from")]
            if len(former) >= 2 and former[-1] in known:
                return self._take(s, former[-1])
            return T.CANNOT, None
        if verb == "give" and "to" in words:
            former = words[:words.index("to")]
            if len(former) >= 2 and former[-1] in known:
                return self._give(s, former[-1])
            return T.CANNOT, None
        if verb in ("open", "close"):
            if len(words) >= 2 and last in known and cls[last] in (_LOC, _REC):
                return self._open(s, last, verb == "open")
            return T.CANNOT, None
        if verb == "toggle" and ("on" in words or "off" in words):
            if len(words) >= 3 and last in known:
                return self._toggle(s, last, "on" in words)
            return T.CANNOT, None
        if verb in APPLIANCE_VERBS:
            if len(words) >= 2 and last in known:
                return self._appliance(s, verb, last)
            return T.CANNOT, None
        if verb in ("clean", "slice") and "with" in words:
            i = words.index("with")
            former, latter = words[:i], words[i:]
            if len(former) >= 2 and len(latter) >= 2 and former[-1] in known and latter[-1] in known:
                if verb == "slice":
                    return self._slice(s, former[-1], latter[-1])
                if cls[former[-1]] == _LOC:
                    return self._clean_loc(s, former[-1], latter[-1])
                return self._clean_obj(s, former[-1], latter[-1])
        return T.CANNOT, None

    # -- preconditions: the benchmark's robot domain, on the planning state --------------------------------------
    def movable(self, o: str) -> bool:
        return self.cls[o] not in (_LOC, "HUMAN")

    def receptacle_kind(self, o: str) -> bool:
        return self.cls[o] in (_LOC, _REC)

    def reachable(self, s: State, o: str, loc: str) -> bool:
        """(inside o loc and (not openable loc or open loc)) or ontop o loc."""
        w = s.where_.get(o)
        if w is None or w[1] != loc:
            return False
        return w[0] == "ontop" or "openable" not in self.abil[loc] or s.has(loc, "open")

    def accepts(self, s: State, container: str, rel: str) -> bool:
        """Whether a thing can be put `rel` (inside / onto) `container`: it has that side, and an inside is open
        if it opens."""
        a = self.abil[container]
        if rel == "inside":
            return "has-inside" in a and ("openable" not in a or s.has(container, "open"))
        return "has-ontop" in a

    # -- effects -----------------------------------------------------------------------------------------------
    @staticmethod
    def set(s: State, o: str, key: str, value: bool, shown: bool = True):
        """Set a state in both states, or (`shown` false) in the planning state only."""
        if not shown:
            s.diverged[(o, key)] = value
            return
        s.diverged.pop((o, key), None)
        if o not in s.own:
            s.shown[o] = dict(s.shown[o])
            s.own.add(o)
        s.shown[o][key] = value

    def _detach(self, s: State, o: str):
        rel = s.where_.pop(o, None)
        if rel is not None:
            s.kids[rel].remove(o)

    def _attach(self, s: State, o: str, rel: str, container: str):
        s.where_[o] = (rel, container)
        insort(s.kids.setdefault((rel, container), []), o, key=self.order.__getitem__)

    def _w(self, o: str) -> str:
        return self.names.wrap[o]

    # -- the verbs ---------------------------------------------------------------------------------------------
    def _move(self, s: State, to: str):
        frm = s.at
        if self.movable(to):
            return T.NOT_ABLE, None
        s.at = to
        return T.RESULTS["move"].format(f=self._w(frm), to=self._w(to)), None

    def _pick(self, s: State, o: str):
        loc = s.at
        if not (s.holding is None and self.reachable(s, o, loc) and loc != H and not self.movable(loc)
                and self.receptacle_kind(loc) and self.movable(o)):
            return T.NOT_ABLE, None
        self._detach(s, o)
        s.holding = o
        return T.RESULTS["pick_loc"].format(x=self._w(o), l=self._w(loc)), ()

    def _pick_from(self, s: State, o: str, rec: str):
        loc = s.at
        if not (s.holding is None and self.reachable(s, o, rec) and self.reachable(s, rec, loc)
                and loc != H and not self.movable(loc) and self.movable(rec) and self.movable(o)
                and self.receptacle_kind(loc) and self.receptacle_kind(rec) and not self.receptacle_kind(o)):
            return T.NOT_ABLE, None
        self._detach(s, o)
        s.holding = o
        return T.RESULTS["pick_rec"].format(x=self._w(o), r=self._w(rec), l=self._w(loc)), ()

    def _put_loc(self, s: State, o: str, loc: str, rel: str):
        if not (s.at == loc and s.holding == o and self.movable(o) and self.accepts(s, loc, rel)):
            return T.NOT_ABLE, None
        s.holding = None
        self._attach(s, o, rel, loc)
        key = "put_in_loc" if rel == "inside" else "put_on_loc"
        return T.RESULTS[key].format(x=self._w(o), l=self._w(loc)), ()

    def _put_rec(self, s: State, o: str, rec: str, rel: str):
        loc = s.at
        if not (s.holding == o and self.reachable(s, rec, loc) and loc != H and not self.movable(loc)
                and self.movable(rec) and self.movable(o) and self.receptacle_kind(loc)
                and self.receptacle_kind(rec) and not self.receptacle_kind(o) and self.accepts(s, rec, rel)):
            return T.NOT_ABLE, None
        s.holding = None
        self._attach(s, o, rel, rec)
        key = "put_in_rec" if rel == "inside" else "put_on_rec"
        return T.RESULTS[key].format(x=self._w(o), r=self._w(rec), l=self._w(loc)), ()

    def _give(self, s: State, o: str):
        if not (s.at == H and s.holding == o and self.movable(o)):
            return T.NOT_ABLE, None
        s.holding = None
        s.human.append(o)
        return T.RESULTS["give"].format(x=self._w(o)), None

    def _take(self, s: State, o: str):
        if not (s.at == H and s.holding is None and o in s.human and self.movable(o)):
            return T.NOT_ABLE, None
        s.human.remove(o)
        s.holding = o
        return T.RESULTS["take"].format(x=self._w(o)), None

    def _switch(self, s: State, o: str, ability: str, state: str, want: bool, result: str):
        """Open/close or toggle on/off: `o` has the ability, is not already so, and is where the robot stands (a
        location) or within its reach."""
        if ability not in self.abil[o] or s.has(o, state) == want:
            return T.NOT_ABLE, None
        if self.cls[o] == _LOC:
            if s.at != o:
                return T.NOT_ABLE, None
        elif not self.reachable(s, o, s.at):
            return T.NOT_ABLE, None
        self.set(s, o, state, want)
        return T.RESULTS[result].format(x=self._w(o)), (o,)

    def _open(self, s: State, o: str, want: bool):
        return self._switch(s, o, "openable", "open", want, "open" if want else "close")

    def _toggle(self, s: State, o: str, on: bool):
        return self._switch(s, o, "toggleable", "toggled", on, "toggle_on" if on else "toggle_off")

    def _appliance(self, s: State, verb: str, o: str):
        """heat / cool / soak `o` at the appliance the robot stands at (`APPLIANCE_VERBS`, the domain's types)."""
        rule = APPLIANCE_VERBS[verb]
        loc = s.at
        w = s.where_.get(o)
        placed = w is not None and w[1] == loc and (rule.placed is None or w[0] == rule.placed)
        if not ((s.holding is None or not rule.empty_hand) and placed and rule.ability in self.abil[o]
                and self.type[loc] in self._heat[verb] and s.has(loc, "toggled")
                and not self.receptacle_kind(o) and not self.movable(loc)):
            return T.NOT_ABLE, None
        for key, value in rule.effects:
            self.set(s, o, key, value)
        if rule.untoggles:
            self.set(s, loc, "toggled", False, shown=False)
        return T.RESULTS[verb].format(x=self._w(o), l=self._w(loc)), (o,)

    def _slice(self, s: State, o: str, tool: str):
        if not (s.holding == tool and self.type[tool] in self.knives and "sliceable" in self.abil[o]
                and s.where_.get(o) == ("ontop", s.at) and not self.receptacle_kind(o)
                and not self.movable(s.at)):
            return T.NOT_ABLE, None
        self.set(s, o, "sliced", True)
        return T.RESULTS["slice"].format(x=self._w(o), t=self._w(tool)), (o,)

    def tool_ready(self, s: State, target: str, tool: str) -> bool:
        a = self.abil[target]
        return (s.holding == tool and ("dustyable" in a or "stainable" in a)
                and ("soakable" not in self.abil[tool] or s.has(tool, "soaked")) and _cleans(a, tool))

    def _clean_obj(self, s: State, o: str, tool: str):
        if not (self.tool_ready(s, o, tool) and self.movable(o) and not self.movable(s.at)
                and self.reachable(s, o, s.at)):
            return T.NOT_ABLE, None
        self.set(s, o, "dusty", False)
        self.set(s, o, "stained", False, shown=False)
        return T.RESULTS["clean"].format(x=self._w(o), t=self._w(tool)), (o,)

    def _clean_loc(self, s: State, loc: str, tool: str):
        if not (self.tool_ready(s, loc, tool) and s.at == loc):
            return T.NOT_ABLE, None
        self.set(s, loc, "dusty", False)
        self.set(s, loc, "stained", False)
        return T.RESULTS["clean"].format(x=self._w(loc), t=self._w(tool)), (loc,)


def _cleans(abilities, tool: str) -> bool:
    """valid-clean-pair: an object with the ability "<t>-cleanable" is cleaned by the object named "<t>#0" (only
    that one: the benchmark's state defines the pair with "#0")."""
    return any(a.endswith("-cleanable") and a.split("-")[0] + "#0" == tool for a in abilities)


# -- names ----------------------------------------------------------------------------------------------------------
class Names:
    """How the benchmark names the scene's objects (`get_obj_name_and_article`), computed per name when first
    needed: `wrap[name]` (results, the human's hands), `label[name]` (the valid actions, cleaned), `abbr(word)`
    (a bare stem → the only object with it)."""

    def __init__(self, objs):
        self._objs = {o.name: o for o in objs}
        stems = [n.split("#")[0] for n in self._objs]
        self._count = Counter(stems)
        self._by_stem = dict(zip(stems, self._objs))
        self.wrap = _Lazy(self._wrap)
        self.label = _Lazy(lambda n: T.clean(T.label(self.wrap[n])))

    def _wrap(self, name: str) -> str:
        if name == H:
            return "human"
        o = self._objs[name]
        return T.wrapped_name(name, o.cls, o.states, self._count[T.stem(name)] == 1)

    def abbr(self, word: str) -> str:
        return self._by_stem[word] if self._count.get(word) == 1 else word


class _Lazy(dict):
    def __init__(self, fn):
        super().__init__()
        self._fn = fn

    def __missing__(self, key):
        v = self[key] = self._fn(key)
        return v


# -- the game's other actions, and the one-shot loop -------------------------------------------------------------
def meta_of(action: str) -> str | None:
    """What the game does with an action that is no robot action (the benchmark checks these first): "help",
    "stop", "look" (also "examine"), "inventory", "question" (any text with "question:"); None for the rest."""
    if action in ("help", "stop", "look", "inventory"):
        return action
    if action == "examine":
        return "look"
    if "question:" in action.lower():
        return "question"
    return None


@dataclass
class Replay:
    """A list of actions run through the rules: one `Step` per action taken, the 1-based step at which the task's
    goal first held (None: never), and the final state. It ends as the game does: at the goal, at ``stop``, or
    at the step limit."""

    steps: list[Step]
    success_step: int | None
    final: State

    def succeeded_within(self, limit: int) -> bool:
        return self.success_step is not None and self.success_step <= limit


def replay(rules: Rules, task, actions: Iterable[str], limit: int | None = None) -> Replay:
    """Run `actions` from the start as the game would (each one a step; "look", questions and the like change
    nothing), stopping at the goal of `task`, at "stop" or after `limit` steps."""
    s = rules.start()
    steps: list[Step] = []
    success = None
    for i, action in enumerate(actions):
        if limit is not None and i >= limit:
            break
        if not isinstance(action, str):
            steps.append(Step(repr(action), T.CANNOT, False))
            continue
        meta = meta_of(action)
        if meta is not None:
            steps.append(Step(action, T.STOP if meta == "stop" else "", False))
            if meta == "stop":
                break
            continue
        step = rules.apply(s, action)
        steps.append(step)
        if task.achieved(s):
            success = i + 1
            break
    return Replay(steps, success, s)
