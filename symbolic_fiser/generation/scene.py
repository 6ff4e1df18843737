"""Scene sampling (spec section 5, step 1): object counts per type, start positions from the placement facts
(object -> receptacle -> location at most), random states per class. Output: a `World` (human on the floor,
hands empty), objects in the benchmark's order (locations, receptacles, food, tools, things)."""
from __future__ import annotations

import numpy as np

from ..world import Obj, World
from .placement import Placement


def _states(placement: Placement, info, relation: str | None, container: str | None,
            rng: np.random.Generator) -> dict:
    out: dict = {}
    for key, rule in placement.states.items():
        if rule["ability"] not in info.abilities:
            continue
        if "p_true" in rule:
            out[key] = bool(rng.random() < rule["p_true"])
        elif "choices" in rule:
            out[key] = rule["choices"][int(rng.integers(len(rule["choices"])))]
        elif "true_if_inside" in rule:
            out[key] = relation == "inside" and container in rule["true_if_inside"]
        else:
            out[key] = bool(rule["value"]) or info.name in rule.get("true_for_types", ())
    return out


def _randint(rng: np.random.Generator, lo: int, hi: int) -> int:
    return int(rng.integers(lo, hi + 1))


def sample_scene(placement: Placement, rng: np.random.Generator) -> World:
    """One random scene. Deterministic for a given generator state."""
    objects: dict[str, Obj] = {}
    by_type: dict[str, list[str]] = {}

    def add(name: str, info, relation, container):
        objects[name] = Obj(name=name, cls=info.cls, subclass=info.subclass, type=info.name,
                            abilities=info.abilities, relation=relation, container=container,
                            states=_states(placement, info, relation, container, rng))
        by_type.setdefault(info.name, []).append(name)

    for subclass, types in placement.hierarchy["LOCATION"].items():
        for t in types:
            add(t, placement.types[t], None, None)

    for cls in placement.classes:
        if cls == "LOCATION":
            continue
        for subclass, all_types in placement.hierarchy[cls].items():
            lo, hi = placement.n_types_range(subclass, len(all_types))
            k = _randint(rng, lo, hi)
            chosen = [all_types[i] for i in rng.choice(len(all_types), size=k, replace=False)]
            olo, ohi = placement.n_objects_range(cls, subclass, several_types=k > 1)
            for t in chosen:
                info = placement.types[t]
                for idx in range(_randint(rng, olo, ohi)):
                    options = []
                    for rel, c in info.positions:
                        if placement.types[c].cls == "LOCATION":
                            options.append((rel, c))
                        elif c in by_type:  # a receptacle type present in the scene: one random object of it
                            names = by_type[c]
                            options.append((rel, names[int(rng.integers(len(names)))]))
                    rel, c = options[int(rng.integers(len(options)))]
                    add(f"{t}#{idx}", info, rel, c)
    return World(objects, human_at=placement.scene.get("human_start", "floor"), human_holding=None)
