"""The robot's text actions (spec section 3) and a simulator with the benchmark's semantics.

Readable actions::

    move to <location> | move to human
    open <x> | close <x>
    pick up <obj> | pick up <obj> from <receptacle>
    put <obj> into|onto <receptacle|location>
    give <obj> to human | take <obj> from human

An object is written ``<type> <k>`` (``notebook 1``) or by its bare type when it is the only object of that type in
the scene (``newspaper``); a location by its name. The benchmark's other verbs (toggle, heat, look, stop, ...) are
read but never change anything here (bring-me tasks never need them).

`parse_robot_action(text)` reads the text only; `Simulator.step` resolves the names against the scene. Text that
cannot be read, or names no object of the scene, is an `RobotActionError` from the parser/resolver; the simulator
counts it as a wasted step, as the benchmark does. A readable action whose preconditions do not hold changes
nothing and also uses a step.

Semantics (bring-me subset): the robot starts on the floor (`ROBOT_START`) and holds at most one thing; at a closed openable location the only object
action is ``open <location>``; ``pick up X`` takes an object directly in/on the current location; ``pick up X from R``
needs R at the current location and open if R is openable; ``give X to human`` needs the robot at the human
(``move to human``) and holding X (the human may already hold other things); a receptacle cannot be put into or
onto another receptacle. Success: the human holds an object of the target set. These are the preconditions of
the benchmark's robot domain (its ``robot_domain.pddl``), restricted to what bring-me tasks use.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field, replace

from ..engine import START
from ..world import World

#: Where the robot starts: on the floor, with an empty hand. The spec says "no location", but the benchmark's
#: environment puts ``(robot-at r floor)`` in its initial state, every episode's observation text says "Now you
#: are standing on the floor", and its ``move to floor`` answers "You move from the floor to the floor." So an
#: object on the floor can be picked up without moving first. The benchmark's expert still always starts with a
#: ``move to`` (see `EXPERT_START`).
ROBOT_START: str | None = START
#: The expert's demonstrations always begin with ``move to <location>``, also ``move to floor``: they are exactly
#: the shortest plans from *no* location (checked on every dev episode).
EXPERT_START: str | None = None
HUMAN = "human"

#: Verbs the benchmark reads that never matter for bring-me tasks: read, then ignored (a wasted step).
OTHER_VERBS = ("toggle", "heat", "cool", "soak", "slice", "clean", "look", "stop", "examine", "inventory",
               "wait", "ask")


class RobotActionError(ValueError):
    """Robot action text that cannot be read, or that names nothing in the scene."""

    def __init__(self, text: str, message: str):
        self.text = text
        self.message = message
        super().__init__(f"cannot read robot action {text!r}: {message}")


@dataclass(frozen=True, slots=True)
class ObjRef:
    """An object as written in an action: ``type`` (bare) or ``type k``."""

    type: str
    index: int | None = None

    def __str__(self) -> str:
        return self.type if self.index is None else f"{self.type} {self.index}"

    def resolve(self, world: World, text: str) -> str:
        """The object's name in `world` (``type#k``, or the location's name)."""
        if self.index is not None:
            name = f"{self.type}#{self.index}"
            if name in world:
                return name
            raise RobotActionError(text, f"there is no {self} in the scene")
        if self.type in world and world[self.type].is_location:
            return self.type
        names = world.of_type(self.type)
        if len(names) == 1:
            return names[0]
        if not names:
            raise RobotActionError(text, f"there is no {self.type} in the scene")
        raise RobotActionError(text, f"{len(names)} objects of type {self.type}: say which, e.g. "
                                     f"'{self.type} {world[names[0]].index}'")


@dataclass(frozen=True, slots=True)
class RobotAction:
    """A parsed robot action. `obj` is the object acted on (for move: the destination, or None for the human);
    `source` the receptacle of ``pick up X from R``; `dest` the receptacle/location of ``put``."""

    verb: str  # move | open | close | pick | put | give | take | one of OTHER_VERBS
    text: str
    obj: ObjRef | None = None
    source: ObjRef | None = None
    dest: ObjRef | None = None
    relation: str | None = None  # put: inside | ontop


_WORD = r"[a-z][a-z0-9_\-]*"
_REF = rf"({_WORD})(?:\s+(\d+))?"
_PATTERNS: tuple[tuple[str, re.Pattern], ...] = tuple((verb, re.compile(p)) for verb, p in (
    ("move_human", r"move to human"),
    ("move", rf"move to {_REF}"),
    ("open", rf"open {_REF}"),
    ("close", rf"close {_REF}"),
    ("pick", rf"pick up {_REF}(?:\s+from\s+{_REF})?"),
    ("put", rf"put {_REF}\s+(into|onto)\s+{_REF}"),
    ("give", rf"give {_REF}\s+to human"),
    ("take", rf"take {_REF}\s+from human"),
))


def _ref(t: str | None, k: str | None) -> ObjRef | None:
    return None if t is None else ObjRef(t, int(k) if k is not None else None)


def parse_robot_action(text: str) -> RobotAction:
    """Read one action string. Raises RobotActionError for text it cannot read."""
    if not isinstance(text, str):
        raise RobotActionError(repr(text), f"expected a string, got {type(text).__name__}")
    norm = " ".join(text.strip().lower().split())
    if not norm:
        raise RobotActionError(text, "empty action")
    for verb, pattern in _PATTERNS:
        m = pattern.fullmatch(norm)
        if not m:
            continue
        g = m.groups()
        if verb == "move_human":
            return RobotAction("move", norm)
        if verb in ("move", "open", "close", "give", "take"):
            return RobotAction(verb, norm, obj=_ref(g[0], g[1]))
        if verb == "pick":
            return RobotAction("pick", norm, obj=_ref(g[0], g[1]), source=_ref(g[2], g[3]))
        return RobotAction("put", norm, obj=_ref(g[0], g[1]), dest=_ref(g[3], g[4]),
                           relation="inside" if g[2] == "into" else "ontop")
    first = norm.split()[0]
    if first in OTHER_VERBS:
        return RobotAction(first, norm)
    known = "move to, open, close, pick up, put ... into/onto, give ... to human, take ... from human"
    if first in ("move", "pick", "put", "give", "take", "open", "close"):
        raise RobotActionError(text, f"malformed {first!r} action; expected one of: {known}")
    raise RobotActionError(text, f"unknown verb {first!r}; expected one of: {known}")


# -- simulation: a thin wrapper of the engine over a `World` ------------------------------------------------------
@dataclass(frozen=True, slots=True)
class SimState:
    """The world plus the robot: where it is (a location name, ``"human"`` or None) and what it holds, and what
    the human holds. The benchmark's human can be handed several things (``human-holding`` is a predicate per
    object); ``world.human_holding`` is the last of them. The world's states are the engine's planning state."""

    world: World
    robot_at: str | None = ROBOT_START
    holding: str | None = None
    human_holds: tuple[str, ...] = ()


@dataclass(frozen=True, slots=True)
class StepResult:
    text: str
    applied: bool  # False: unreadable or not applicable (a wasted step)
    message: str  # the engine's result text (the benchmark's, cleaned)
    state: SimState


@dataclass
class Rollout:
    """The result of running a list of actions: one StepResult per executed action."""

    steps: list[StepResult] = field(default_factory=list)
    success_step: int | None = None  # 1-based step after which the human first held a target

    @property
    def final(self) -> SimState | None:
        return self.steps[-1].state if self.steps else None

    def succeeded_within(self, limit: int) -> bool:
        return self.success_step is not None and self.success_step <= limit


class Simulator:
    """The engine's rules (`symbolic_fiser.engine.Rules`) on a `SimState`, for callers that keep a `World` (the
    planner's view, e.g. the asking robot's model of the game). Stateless: every call returns a new state. The
    rules are the game's, byte for byte; only the state's form differs (one `World`, the planning state)."""

    def __init__(self):
        self._rules: dict[tuple, object] = {}

    def start(self, world: World, robot_at: str | None = ROBOT_START) -> SimState:
        held = (world.human_holding,) if world.human_holding is not None else ()
        return SimState(world, robot_at, None, held)

    def rules(self, world: World):
        """The engine's rules for the scene's objects (their names, classes, types and abilities do not change as
        things move, so one `Rules` serves every state of a scene)."""
        from ..engine import Rules
        key = tuple(world.objects)
        r = self._rules.get(key)
        if r is None:
            if len(self._rules) > 64:
                self._rules.clear()
            r = self._rules[key] = Rules(world)
        return r

    def step(self, state: SimState, text: str) -> StepResult:
        from ..engine import H, NOT_DONE, State
        from ..game.texts import clean
        if not isinstance(text, str):
            return StepResult(repr(text), False, "I cannot understand.", state)
        rules = self.rules(state.world)
        w = state.world
        shown = {o.name: o.states for o in w}
        where = {o.name: (o.relation, o.container) for o in w if o.relation is not None}
        kids: dict = {}
        for n, rel in where.items():
            kids.setdefault(rel, []).append(n)
        at = H if state.robot_at == HUMAN else state.robot_at
        nowhere = at is None  # the expert's start: only a move can apply
        s = State(shown, where, kids, "floor" if nowhere else at, state.holding, list(state.human_holds))
        words = text.split()
        if nowhere and words[:1] != ["move"]:
            return StepResult(text, False, "You are not able to do so.", state)
        result = rules.apply(s, text)
        message = clean(result.text)
        if nowhere and result.applied:
            message = message.replace("You move from the floor to", "You move to", 1)
        if result.text in NOT_DONE:
            return StepResult(text, False, message, state)
        moved = {state.holding, s.holding} | set(result.changed or ()) | {o for o, _ in s.diverged}
        changed = []
        for o in moved - {None, H}:
            obj = w[o]
            rel = s.where_.get(o)
            states = {k: s.has(o, k) if isinstance(v, bool) else v for k, v in s.shown[o].items()}
            obj = obj.placed(*(rel if rel is not None else (None, None)))
            if states != dict(obj.states):
                obj = replace(obj, states=states)
            changed.append(obj)
        if changed:
            w = w.with_objects(changed)
        human = tuple(s.human)
        if human != state.human_holds:
            w = w.with_human(holding=human[-1] if human else None)
        robot_at = HUMAN if s.at == H else s.at
        return StepResult(text, True, message, SimState(w, robot_at, s.holding, human))

    def run(self, state: SimState, actions, targets=(), limit: int | None = None) -> Rollout:
        """Execute `actions` in order (at most `limit` of them); record when the human first holds a target."""
        targets = set(targets)
        out = Rollout()
        for i, text in enumerate(actions):
            if limit is not None and i >= limit:
                break
            r = self.step(state, text)
            out.steps.append(r)
            state = r.state
            if out.success_step is None and not targets.isdisjoint(state.human_holds):
                out.success_step = i + 1
        return out
