"""The robot's state actions as data: ``robot_actions.txt`` in the domain folder (domains/handmethat).

Each ``action`` line says which objects a state action (heat, cool, soak, slice, clean) applies to, what the
robot must hold, where the object must rest and in which state that place must be, and what the action changes;
each ``goal`` line says which states a change_state task's verb asks for. The planner (planning/tasks.py) grounds
its operators from these rows; no type of appliance, knife or sink is named in code.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from ..logic.domain import DomainError, default_domain_path

FILE = "robot_actions.txt"
HANDS = ("empty", "any", "knife", "cleaning")
RELATIONS = ("inside", "ontop", "in-or-on", "reach")
CLEANABLE = "-cleanable"

#: a state literal: (state, value), e.g. ("toggled", True); "-dusty" is ("dusty", False)
Literal = tuple[str, bool]


@dataclass(frozen=True)
class StateAction:
    verb: str
    #: alternatives of abilities the object needs (any one of them)
    abilities: tuple[str, ...]
    not_receptacle: bool
    #: what the robot holds: "empty", "any", a type ("knife"), or "cleaning" (a valid cleaning tool)
    hand: str
    #: the types of location the robot stands at with the object; () = any location
    places: tuple[str, ...]
    relation: str
    place_needs: tuple[Literal, ...]
    effects: tuple[Literal, ...]
    place_effects: tuple[Literal, ...]

    def applies_to(self, abilities, is_receptacle: bool) -> bool:
        return any(a in abilities for a in self.abilities) and not (self.not_receptacle and is_receptacle)

    def place_fits(self, place_type: str) -> bool:
        return not self.places or place_type in self.places


@dataclass(frozen=True)
class RobotDomain:
    actions: dict[str, StateAction]
    #: verb -> the state literals a change_state task with that verb asks for
    goals: dict[str, tuple[Literal, ...]]
    #: hand -> (ability, state literal): a tool held for that hand with that ability must have that state
    ready: dict[str, tuple[tuple[str, Literal], ...]]
    #: verb -> (ability, state): the verbs the robot's switches do (open X, toggle on X)
    switches: dict[str, tuple[str, str]]

    @staticmethod
    def cleaning_tools(abilities) -> list[str]:
        """The tools that clean an object with these abilities (the benchmark's valid-clean-pair): for each
        ability "<t>-cleanable", the object named "<t>#0" (only that one: the benchmark's state pairs "#0")."""
        return [a[: -len(CLEANABLE)] + "#0" for a in abilities if a.endswith(CLEANABLE)]

    def goal(self, verb: str) -> tuple[Literal, ...]:
        try:
            return self.goals[verb]
        except KeyError:
            raise ValueError(f"unknown change_state verb {verb!r}; known: {', '.join(sorted(self.goals))}") from None


def _literals(text: str, where: str, path: Path, line: int) -> tuple[Literal, ...]:
    if text == "-":
        return ()
    out = []
    for part in text.split(","):
        if len(part) < 2 or part[0] not in "+-":
            raise DomainError(f"{where}: expected +state or -state, got {part!r}", source=str(path), line=line)
        out.append((part[1:], part[0] == "+"))
    return tuple(out)


def parse_robot_domain(text: str, path: Path | str = FILE) -> RobotDomain:
    path = Path(path)
    actions: dict[str, StateAction] = {}
    goals: dict[str, tuple[Literal, ...]] = {}
    ready: dict[str, list] = {}
    switches: dict[str, tuple[str, str]] = {}
    for n, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        cols = line.split()
        if cols[0] == "goal" and len(cols) == 3:
            goals[cols[1]] = _literals(cols[2], "goal states", path, n)
        elif cols[0] == "switch" and len(cols) == 4:
            switches[cols[1]] = (cols[2], cols[3])
        elif cols[0] == "ready" and len(cols) == 4:
            lits = _literals(cols[3], "ready state", path, n)
            if len(lits) != 1:
                raise DomainError("ready: expected one +state or -state", source=str(path), line=n)
            ready.setdefault(cols[1], []).append((cols[2], lits[0]))
        elif cols[0] == "action" and len(cols) == 9:
            _, verb, obj, hand, place, rel, needs, eff, peff = cols
            if hand not in HANDS:
                raise DomainError(f"hand must be one of {', '.join(HANDS)}, got {hand!r}", source=str(path), line=n)
            if rel not in RELATIONS:
                raise DomainError(f"relation must be one of {', '.join(RELATIONS)}, got {rel!r}",
                                  source=str(path), line=n)
            parts = obj.split(",")
            actions[verb] = StateAction(
                verb, tuple(parts[0].split("|")), "!receptacle" in parts[1:], hand,
                () if place == "location" else tuple(place.split(",")), rel,
                _literals(needs, "place-needs", path, n), _literals(eff, "effects", path, n),
                _literals(peff, "place-effects", path, n))
        else:
            raise DomainError("expected 'action' with 8 columns, 'goal VERB STATES', 'ready HAND ABILITY STATE' or "
                              "'switch VERB ABILITY STATE'", source=str(path), line=n)
    return RobotDomain(actions, goals, {h: tuple(v) for h, v in ready.items()}, switches)


@lru_cache(maxsize=4)
def load_robot_domain(folder: str | None = None) -> RobotDomain:
    """The robot's state actions of a domain folder (default: the HandMeThat domain)."""
    path = Path(folder) / FILE if folder is not None else default_domain_path() / FILE
    return parse_robot_domain(path.read_text(encoding="utf-8"), path)
