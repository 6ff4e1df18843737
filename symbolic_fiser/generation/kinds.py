"""What the generator hangs off the benchmark's instruction kinds (spec section 10), and the choice of (kind, goal)
pairs.

A kind is the one registry's value (`symbolic_fiser.kinds.Kind`, from the domain's ``tasks.json``: its meaning
cost, whether its meanings have the category at the subclass level, what its argument is, what naming the
argument costs the speaker and whether the speaker may leave it out). `Verb` is one of the robot's state operators (change_state): the abilities that allow
it, the states it needs and sets, the sentence's particle. `parse_goals` reads ``0,4,15``, ``0-10``, ``all`` or a
named goal set (``v2``); `parse_kinds` reads ``bring_me,move_to``.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from ..kinds import KIND_NAMES, Kind, kind_of
from .placement import DEFAULT_DOMAIN

DEFAULT_KINDS = ("bring_me",)


class TasksError(ValueError):
    """A tasks file that cannot be used: names the file and the field."""

    def __init__(self, path, field: str, message: str):
        super().__init__(f"{path}: field {field!r}: {message}")


@dataclass(frozen=True)
class Verb:
    name: str
    abilities: tuple[str, ...]
    needs: tuple[tuple[str, object], ...]
    sets: tuple[tuple[str, object], ...]
    particle: str  # as the sentence puts it after the verb or the object: " up", "" (soak)
    goal: tuple[tuple[str, object], ...] = ()  # the states a change_state task with this verb asks for

    def applies_to(self, obj) -> bool:
        """The robot's operator for this verb applies to `obj` (an `Obj`): it has one of the abilities and the
        states the operator needs."""
        if not any(a in obj.abilities for a in self.abilities):
            return False
        return all(obj.states.get(k) == v for k, v in self.needs)

    def apply(self, obj):
        """`obj` after the operator: the states it sets, where the object has them."""
        new = obj
        for k, v in self.sets:
            if k in obj.states:
                new = new.with_state(k, v)
        return new

    def done(self, obj) -> bool:
        """The object has what a task with the verb asks for (a state it does not have counts as asked for when
        the asked value is false: "clean" of a thing that cannot be stained)."""
        return all(bool(obj.states.get(k, False)) == bool(v) for k, v in self.goal)


@dataclass(frozen=True)
class Tasks:
    path: str
    verbs: dict  # name -> Verb (in the file's order)
    goal_sets: dict  # name -> text ("0-68") or list of ids
    state_relevance: dict = None  # state word -> {"movable": [types], "positions": [types]}


def load_tasks(domain: str | Path | None = None) -> Tasks:
    """The verbs of a domain folder: ``tasks.json`` (shared with the language: each verb's particle and abilities)
    and ``generation.json`` (the generator's own: the robot's state operators; goal sets; state relevance). The
    kinds are the registry's (`symbolic_fiser.kinds`)."""
    return _load(str(Path(domain) if domain is not None else DEFAULT_DOMAIN))


def _read(path: Path) -> dict:
    try:
        return json.loads(path.read_text())
    except OSError as e:
        raise TasksError(path, "<file>", f"cannot read: {e.strerror or e}") from None
    except json.JSONDecodeError as e:
        raise TasksError(path, "<json>", f"not valid JSON: {e}") from None


def _field(path, raw: dict, where: str, key: str):
    if key not in raw:
        raise TasksError(path, f"{where}.{key}", "missing")
    return raw[key]


@lru_cache(maxsize=4)
def _load(domain: str) -> Tasks:
    folder = Path(domain)
    if folder.is_file():
        folder = folder.parent
    tpath, gpath = folder / "tasks.json", folder / "generation.json"
    shared, own = _read(tpath), _read(gpath)
    verbs = {}
    for name, v in _field(tpath, shared, "", "verbs").items():
        r = _field(gpath, own.get("robot_verbs", {}), "robot_verbs", name)
        particle = str(_field(tpath, v, f"verbs.{name}", "particle"))
        verbs[name] = Verb(name, tuple(_field(tpath, v, f"verbs.{name}", "abilities")),
                           tuple(_field(gpath, r, f"robot_verbs.{name}", "needs").items()),
                           tuple(_field(gpath, r, f"robot_verbs.{name}", "sets").items()),
                           f" {particle}" if particle else "",
                           tuple(_field(tpath, v, f"verbs.{name}", "goal").items()))
    rel = {}
    for word, r in own.get("state_relevance", {}).items():
        rel[word] = {"movable": tuple(_field(gpath, r, f"state_relevance.{word}", "movable")),
                     "positions": tuple(_field(gpath, r, f"state_relevance.{word}", "positions"))}
    return Tasks(f"{tpath} + {gpath.name}", verbs, dict(own.get("goal_sets", {})), rel)


def _ids(text: str, where: str) -> list[int]:
    out: list[int] = []
    for part in text.replace(" ", "").split(","):
        if not part:
            continue
        try:
            if "-" in part[1:]:
                a, b = part.split("-", 1)
                lo, hi = int(a), int(b)
                if hi < lo:
                    raise ValueError
                out.extend(range(lo, hi + 1))
            else:
                out.append(int(part))
        except ValueError:
            raise ValueError(f"{where}: expected goal ids like 0,4,15 or 0-10, got {part!r}") from None
    return out


def parse_goals(spec: str | None, known: tuple[int, ...], tasks: Tasks) -> tuple[int, ...] | None:
    """Goal ids from a --goals text: ids and ranges (``0,4,15``, ``30-36``), ``all`` (every template the domain
    has) or a goal set of the tasks file (``v2``); None for no text (the domain's templates). Kept in the order
    given, without repeats. A named set may list ids the domain does not have yet: those are an error here, as
    any unknown id, so that a run never quietly makes fewer goals than asked."""
    if spec is None:
        return None
    spec = spec.strip()
    if spec == "all":
        return tuple(known)
    if spec in tasks.goal_sets:
        s = tasks.goal_sets[spec]
        ids = _ids(s, f"goal set {spec!r}") if isinstance(s, str) else [int(x) for x in s]
    else:
        ids = _ids(spec, "--goals")
    if not ids:
        raise ValueError(f"--goals {spec!r}: no goal ids")
    return tuple(dict.fromkeys(ids))


def parse_kinds(spec: str | None) -> tuple[str, ...]:
    """Kind names from a --kinds text (``bring_me,move_to``, ``all``: every kind of the registry), kept in the
    order given, without repeats; None: `DEFAULT_KINDS`."""
    if spec is None:
        return DEFAULT_KINDS
    names = [k for k in spec.replace(" ", "").split(",") if k]
    if spec.strip() == "all":
        names = list(KIND_NAMES)
    if not names:
        raise ValueError("--kinds: no kind given")
    for n in names:
        kind_of(n)  # raises with the known names
    return tuple(dict.fromkeys(names))


def _term_types(term, placement) -> list[str] | None:
    """The object types a template term can stand for (None: a location, or not known here)."""
    from ..logic.formula import Cat, Loc, ObjConst, ObjSlot, Slot, SlotObj
    if term is None or isinstance(term, Loc):
        return None
    if isinstance(term, (ObjSlot, ObjConst)):
        return [term.type]
    slot = term.slot if isinstance(term, SlotObj) else term
    if isinstance(slot, Slot):
        cls = placement.class_of_subclass(slot.subclass)
        return placement.subclass_types(cls, slot.subclass) if cls is not None else None
    if isinstance(slot, Cat):
        if slot.level == "type":
            return [slot.name]
        if slot.level == "subclass":
            cls = placement.class_of_subclass(slot.name)
            return placement.subclass_types(cls, slot.name) if cls is not None else None
    return None


def kind_possible(kind: Kind, patterns, placement, tasks: Tasks) -> bool:
    """Can the benchmark ever pose this kind on a template with these sub-goal patterns? change_state needs a
    state a robot verb sets (verbs' ``sets``) asked of a movable subject or target whose types can take that verb
    (their abilities); otherwise no state operator is ever useful and the benchmark's generator loops forever.
    The other kinds: always. A term whose types are not known here counts as possible."""
    if kind.argument != "verb":
        return True
    settable = {lit: [v for v in tasks.verbs.values() if lit in v.sets] for v0 in tasks.verbs.values()
                for lit in v0.sets}
    for p in patterns:
        for lits, term in ((p.subject_states, p.subject), (p.target_states, p.target)):
            for lit in lits:
                verbs = settable.get(lit, [])
                if not verbs:
                    continue
                types = _term_types(term, placement)
                if types is None:
                    if term is not None and not _is_location(term):
                        return True
                    continue
                for t in types:
                    info = placement.types.get(t)
                    if info is not None and any(any(a in info.abilities for a in v.abilities) for v in verbs):
                        return True
    return False


def _is_location(term) -> bool:
    from ..logic.formula import Loc
    return isinstance(term, Loc)
