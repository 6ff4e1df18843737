"""The benchmark's valid-action list (its `get_valid_actions`), printed from the *shown* states (the object
dictionary), not the planning state the rules read: `valid_actions(rules, state)`. It lists more than the rules
carry out in places (`engine_check.DIVERGENCES`) and leaks: with empty hands "open R" is listed for a closed
receptacle R only when something is inside it. A robot must not read it (docs/game.md)."""
from __future__ import annotations

from .. import engine as E
from . import texts as T

_REC = "RECEPTACLE"
H = T.HUMAN


def valid_actions(rules: E.Rules, s: E.State) -> list[str]:
    """The list now, cleaned as the wrapper cleans it, duplicates dropped, in a fixed order."""
    out = ["move to human" if loc == H else f"move to {loc}" for loc in rules.locations]
    at, held, shown, abil, lab, kids = s.at, s.holding, s.shown, rules.abil, rules.names.label, s.kids
    if at == H:
        if held is not None:
            out.append(f"give {lab[held]} to human")
        else:
            out.extend(f"take {lab[o]} from human" for o in s.human)
        return _valid_text(out)
    a = abil[at]
    if "has-inside" in a:
        if "openable" in a:
            if not shown[at]["open"]:
                out.append(f"open {at}")
                prep = None
            else:
                out.append(f"close {at}")
                prep = "inside"
        else:
            prep = "inside"
    else:
        prep = "ontop"
    if "toggleable" in a:
        out.append(f"toggle off {at}" if shown[at]["toggled"] else f"toggle on {at}")
    if held is not None:
        st = T.stem(held)
        knife, cleaner = st in rules.knives, st in rules.cleaning_tools
        h = lab[held]
        held_rec = rules.cls[held] == _REC
        if cleaner and "stainable" in a:
            out.append(f"clean {at} with {h}")
        if prep:
            out.append(f"put {h} {'into' if prep == 'inside' else 'onto'} {at}")
            for rec in kids.get((prep, at), ()):
                ra = abil[rec]
                if "toggleable" in ra:
                    out.append(f"toggle off {lab[rec]}" if shown[rec]["toggled"] else f"toggle on {lab[rec]}")
                if knife and "sliceable" in ra:
                    out.append(f"slice {lab[rec]} with {h}")
                if cleaner and "dustyable" in ra:
                    out.append(f"clean {lab[rec]} with {h}")
                if "has-inside" in ra:
                    if "openable" in ra:
                        if not shown[rec]["open"]:
                            out.append(f"open {rec}")
                        else:
                            out.append(f"close {rec}")
                            if not held_rec:
                                out.append(f"put {h} into {lab[rec]}")
                    elif not held_rec:
                        out.append(f"put {h} into {lab[rec]}")
                elif "has-ontop" in ra and not held_rec:
                    out.append(f"put {h} onto {lab[rec]}")
        return _valid_text(out)
    if prep:
        for rec in kids.get((prep, at), ()):
            ra = abil[rec]
            if "toggleable" in ra:
                out.append(f"toggle off {lab[rec]}" if shown[rec]["toggled"] else f"toggle on {lab[rec]}")
            out.append(f"pick up {lab[rec]}")
            if "has-inside" in ra:
                inner = kids.get(("inside", rec), ())
                if "openable" in ra:
                    if inner:
                        if not shown[rec]["open"]:
                            out.append(f"open {rec}")
                        else:
                            out.append(f"close {rec}")
                            out.extend(f"pick up {lab[o]} from {lab[rec]}" for o in inner)
                else:
                    out.extend(f"pick up {lab[o]} from {lab[rec]}" for o in inner)
            elif "has-ontop" in ra:
                out.extend(f"pick up {lab[o]} from {lab[rec]}" for o in kids.get(("ontop", rec), ()))
    if shown[at].get("toggled"):  # the benchmark offers these by the location's name
        for verb, rel in rules.appliances.at(at):
            ability = E.APPLIANCE_VERBS[verb].ability
            out.extend(f"{verb} {lab[o]}" for o in kids.get((rel, at), ()) if ability in abil[o])
    return _valid_text(out)


def _valid_text(actions: list[str]) -> list[str]:
    """The wrapper's cleaning of the valid list, duplicates dropped (the benchmark's list is a set)."""
    return list(dict.fromkeys(T.clean(a) for a in actions))
