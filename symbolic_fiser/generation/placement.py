"""The scene sample space of a domain (``domains/<name>/placement.json``): types with their class, subclass,
abilities and allowed start positions, the count rules and the state rules. Plain data, read once."""
from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

DEFAULT_DOMAIN = Path(__file__).resolve().parent.parent.parent / "domains" / "handmethat"


class PlacementError(ValueError):
    """A placement file that cannot be used: names the file and the field."""

    def __init__(self, path, field: str, message: str):
        super().__init__(f"{path}: field {field!r}: {message}")


@dataclass(frozen=True)
class TypeInfo:
    name: str
    cls: str
    subclass: str
    abilities: tuple[str, ...]
    positions: tuple[tuple[str, str], ...]  # (relation, container type) ; empty for locations


@dataclass(frozen=True)
class Placement:
    path: str
    classes: tuple[str, ...]
    hierarchy: dict  # class -> subclass -> [types] (in the domain's order)
    types: dict  # type -> TypeInfo
    scene: dict
    states: dict  # state key -> rule (ordered)

    def subclass_types(self, cls: str, subclass: str) -> list[str]:
        return list(self.hierarchy[cls][subclass])

    def class_of_subclass(self, subclass: str) -> str | None:
        for cls, subs in self.hierarchy.items():
            if subclass in subs:
                return cls
        return None

    def n_types_range(self, subclass: str, n_available: int) -> tuple[int, int]:
        rule = self.scene["n_types"].get(subclass, self.scene["n_types"]["default"])
        lo, hi = rule
        hi = n_available if hi is None else min(hi, n_available)
        return min(lo, hi), hi

    def n_objects_range(self, cls: str, subclass: str, several_types: bool) -> tuple[int, int]:
        rule = self.scene["n_objects_by_subclass"].get(subclass) or self.scene["n_objects"][cls]
        return tuple(rule["several_types" if several_types else "one_type"])


def load_placement(domain: str | Path | None = None) -> Placement:
    """Read ``placement.json`` from a domain folder (or a file path)."""
    return _load(str(Path(domain) if domain is not None else DEFAULT_DOMAIN))


@lru_cache(maxsize=4)
def _load(domain: str) -> Placement:
    path = Path(domain)
    if path.is_dir():
        path = path / "placement.json"
    try:
        raw = json.loads(path.read_text())
    except OSError as e:
        raise PlacementError(path, "<file>", f"cannot read: {e.strerror or e}") from None
    except json.JSONDecodeError as e:
        raise PlacementError(path, "<json>", f"not valid JSON: {e}") from None
    for key in ("classes", "hierarchy", "types", "scene", "states"):
        if key not in raw:
            raise PlacementError(path, key, "missing")
    types = {}
    for name, t in raw["types"].items():
        for key in ("class", "subclass", "abilities"):
            if key not in t:
                raise PlacementError(path, f"types.{name}.{key}", "missing")
        positions = tuple((rel, c) for rel, c in t.get("positions", ()))
        for rel, c in positions:
            if rel not in ("inside", "ontop") or c not in raw["types"]:
                raise PlacementError(path, f"types.{name}.positions", f"bad position {rel!r} {c!r}")
        types[name] = TypeInfo(name, t["class"], t["subclass"], tuple(t["abilities"]), positions)
    return Placement(str(path), tuple(raw["classes"]), raw["hierarchy"], types, raw["scene"], raw["states"])
