#!/usr/bin/env python3
"""Derive domains/handmethat/placement.json (the scene sample space in the project's own format) from the
benchmark's reference data: ``object_sample_space`` (where each kind of object may start, how static states are
drawn) and ``nodes.json`` (class, subclass and abilities of every type).

What the output holds, per type: its class, subclass, abilities and the containers it may start in/on. A position
entry of the benchmark names a location, a receptacle subclass or a receptacle type; the benchmark's sampler only
ever resolves a *receptacle type* name (a subclass name such as ``utensil`` or ``bag`` that is not also a type never
yields a position), so the derived facts keep locations and receptacle types and drop the rest (the dropped
entries are listed under ``dropped_positions`` for the record). The count rules (how many types of a subclass and
how many objects of a type a scene has) and the state rules are facts of the benchmark's scene sampler, written
here as data.

Usage: python3 scripts/convert_placement.py [REFERENCE_DIR] [OUT]
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_REF = ROOT.parent / "shared" / "reference" / "handmethat"
DEFAULT_OUT = ROOT / "domains" / "handmethat" / "placement.json"
CLASSES = ("LOCATION", "RECEPTACLE", "FOOD", "TOOL", "THING")


def read_positions(path: Path) -> dict[str, list[str]]:
    """The POSITION section: key (subclass or type) -> container names."""
    out: dict[str, list[str]] = {}
    reading = False
    for line in path.read_text().splitlines():
        words = line.split()
        if not words:
            continue
        if words[0].startswith("_"):
            reading = False if reading else reading
        if reading:
            out[words[0]] = words[1:]
        if words[0] == "POSITION":
            reading = True
    return out


def read_hierarchy(nodes: dict) -> dict[str, dict[str, list[str]]]:
    hierarchy: dict[str, dict[str, list[str]]] = {c: {} for c in CLASSES}
    for t, n in nodes.items():
        hierarchy[n["class"]].setdefault(n["subclass"], []).append(t)
    return hierarchy


def convert(ref: Path) -> dict:
    nodes = json.loads((ref / "nodes.json").read_text())
    raw_positions = read_positions(ref / "object_sample_space")
    hierarchy = read_hierarchy(nodes)
    locations = [t for t, n in nodes.items() if n["class"] == "LOCATION"]
    receptacle_types = {t for t, n in nodes.items() if n["class"] == "RECEPTACLE"}

    types: dict[str, dict] = {}
    dropped: dict[str, list[str]] = {}
    for t, n in nodes.items():
        entry = {"class": n["class"], "subclass": n["subclass"], "abilities": list(n["ability"])}
        if n["class"] != "LOCATION":
            key = t if t in raw_positions else n["subclass"]
            if key not in raw_positions:
                raise SystemExit(f"{ref / 'object_sample_space'}: no position rule for type {t!r}")
            keep, drop = [], []
            for c in raw_positions[key]:
                if c in locations:
                    rel = "inside" if nodes[c]["subclass"] == "inside" else "ontop"
                    keep.append([rel, c])
                elif n["class"] != "RECEPTACLE" and c in receptacle_types:  # receptacles start on locations only
                    rel = "inside" if "has-inside" in nodes[c]["ability"] else "ontop"
                    keep.append([rel, c])
                else:
                    drop.append(c)
            if not keep:
                raise SystemExit(f"type {t!r}: no usable start position in {raw_positions[key]}")
            entry["positions"] = keep
            if drop:
                dropped[n["subclass"]] = sorted(set(drop))
        types[t] = entry

    scene = {
        "human_start": "floor",
        # how many types of a subclass a scene holds: [low, high] inclusive; null high = all types
        "n_types": {"default": [1, None], "tableware": [3, None], "bag": [3, None],
                    "piece_of_cloth": [3, 3], "cleaning_tool": [3, 3], "cutlery": [3, 3]},
        # how many objects of one type, by class: when the subclass has one type / several types present
        "n_objects": {
            "RECEPTACLE": {"one_type": [3, 3], "several_types": [1, 3]},
            "FOOD": {"one_type": [3, 3], "several_types": [2, 3]},
            "TOOL": {"one_type": [1, 3], "several_types": [1, 3]},
            "THING": {"one_type": [2, 3], "several_types": [1, 3]},
        },
        "n_objects_by_subclass": {s: {"one_type": [2, 3], "several_types": [2, 3]} for s in
                                  ("toiletry", "writing_tool", "cutlery", "cleansing", "electrical_device",
                                   "illumination_tool")},
    }
    states = {
        # state key -> rule; the order is the order states are written in an object's dict
        "open": {"ability": "openable", "value": False},
        "cooked": {"ability": "cookable", "true_if_inside": ["stove", "oven", "microwave"]},
        "frozen": {"ability": "freezable", "true_if_inside": ["refrigerator"]},
        "sliced": {"ability": "sliceable", "value": False},
        "soaked": {"ability": "soakable", "value": False},
        "toggled": {"ability": "toggleable", "value": False, "true_for_types": ["refrigerator"]},
        "dusty": {"ability": "dustyable", "p_true": 1 / 3},
        "stained": {"ability": "stainable", "p_true": 1 / 3},
        "color": {"ability": "has-color", "choices": ["red", "green", "blue"]},
        "size": {"ability": "has-size", "choices": ["large", "small"]},
    }
    return {
        "about": "HandMeThat v2 scene sample space, derived by scripts/convert_placement.py from the benchmark's "
                 "object_sample_space and nodes.json. Do not edit by hand.",
        "classes": list(CLASSES),
        "hierarchy": hierarchy,
        "types": types,
        "scene": scene,
        "states": states,
        "dropped_positions": dropped,
    }


def main(argv: list[str]) -> int:
    ref = Path(argv[1]) if len(argv) > 1 else DEFAULT_REF
    out = Path(argv[2]) if len(argv) > 2 else DEFAULT_OUT
    data = convert(ref)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(data, indent=1) + "\n")
    print(f"wrote {out}: {len(data['types'])} types")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
