#!/usr/bin/env python3
"""Derive symbolic-fiser's own HandMeThat domain files from the benchmark's reference data.

Reads ``hierarchy.json`` and ``nodes.json`` of the benchmark's reference folder (default ../shared/reference/handmethat)
and writes, in the project's own plain-text formats (see docs/goal-language.md):

  taxonomy.txt   one line per subclass:  CLASS  subclass  type type ...
  locations.txt  one line per location:  name  relation(inside|ontop)  [openable] [toggleable]
  states.txt     one line per state:     state  values(bool | v1 v2 ...)  carried-by-ability

The goal templates (templates.goals) are written by hand in the goal language; this script does not touch them,
nor the generator's placement files.

    python3 scripts/convert_reference.py [--reference DIR] [--out domains/handmethat]
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# state key -> (values, ability that gives an object the state). The ability names are the reference's; the
# values are those the benchmark's objects take (spec section 2).
STATES = [
    ("dusty", "bool", "dustyable"),
    ("stained", "bool", "stainable"),
    ("open", "bool", "openable"),
    ("toggled", "bool", "toggleable"),
    ("cooked", "bool", "cookable"),
    ("frozen", "bool", "freezable"),
    ("sliced", "bool", "sliceable"),
    ("soaked", "bool", "soakable"),
    ("color", "red green blue", "has-color"),
    ("size", "large small", "has-size"),
]


def convert(reference: Path, out: Path) -> list[Path]:
    hierarchy = json.loads((reference / "hierarchy.json").read_text())
    nodes = json.loads((reference / "nodes.json").read_text())
    out.mkdir(parents=True, exist_ok=True)
    written = []

    width_c = max(len(c) for c in hierarchy) + 2
    width_s = max(len(s) for subs in hierarchy.values() for s in subs) + 2
    lines = ["# HandMeThat taxonomy: class > subclass > type (derived by scripts/convert_reference.py)",
             f"# {'class'.ljust(width_c - 2)}{'subclass'.ljust(width_s)}types"]
    n_types = 0
    for cls, subs in hierarchy.items():
        for sub, types in subs.items():
            lines.append(f"{cls.ljust(width_c)}{sub.ljust(width_s)}{' '.join(types)}")
            n_types += len(types)
    lines.append(f"# {len(hierarchy)} classes, {sum(len(s) for s in hierarchy.values())} subclasses, {n_types} types")
    path = out / "taxonomy.txt"
    path.write_text("\n".join(lines) + "\n")
    written.append(path)

    lines = ["# HandMeThat locations: name, how things rest in/on it, and what can be done to it",
             "# name          relation  abilities"]
    for relation, names in hierarchy["LOCATION"].items():
        for name in names:
            abil = [a for a in ("openable", "toggleable") if a in nodes[name]["ability"]]
            lines.append(f"{name.ljust(16)}{relation.ljust(10)}{' '.join(abil)}".rstrip())
    path = out / "locations.txt"
    path.write_text("\n".join(lines) + "\n")
    written.append(path)

    lines = ["# Object states: name, values (bool or a list of words), the ability that gives an object the state",
             "# state    values            ability"]
    for name, values, ability in STATES:
        if not any(ability in n["ability"] for n in nodes.values()):
            raise SystemExit(f"ability {ability!r} not found in {reference / 'nodes.json'}")
        lines.append(f"{name.ljust(11)}{values.ljust(18)}{ability}")
    path = out / "states.txt"
    path.write_text("\n".join(lines) + "\n")
    written.append(path)
    return written


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--reference", type=Path, default=ROOT.parent / "shared" / "reference" / "handmethat")
    p.add_argument("--out", type=Path, default=ROOT / "domains" / "handmethat")
    args = p.parse_args(argv)
    for path in convert(args.reference, args.out):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
