"""The whole benchmark's headline row of an `eval --out` file: success within the demo length by level, over
all episodes, and per task kind with its levels weighted as v2 dev's (31 / 438 / 170 / 29, over the levels the
kind has: issue #24's rule), as one markdown row per file.

    python3 benchmarks/kind_table.py runs/fiser.jsonl runs/goal-oracle.jsonl [--metric success_at_demo]

Rows: `| agent | L1 | L2 | L3 | L4 | all | bring_me | move_to | change_state |` (percent, one decimal).
"""
from __future__ import annotations

import argparse
import json
from collections import defaultdict

#: the v2 dev set's episodes per level: the weights of a kind's levels (issue #24)
V2_WEIGHTS = {1: 31, 2: 438, 3: 170, 4: 29}
KINDS = ("bring_me", "move_to", "change_state")


def rows(path: str, metric: str):
    out = []
    for line in open(path):
        r = json.loads(line)
        if r.get("errors") and metric not in r.get("metrics", {}):
            continue
        out.append(r)
    return out


def weighted(cells: dict, levels) -> float | None:
    have = [lv for lv in levels if cells.get(lv)]
    if not have:
        return None
    z = sum(V2_WEIGHTS[lv] for lv in have)
    return sum(V2_WEIGHTS[lv] * sum(cells[lv]) / len(cells[lv]) for lv in have) / z


def table_row(path: str, metric: str = "success_at_demo") -> str:
    recs = rows(path, metric)
    by_level, by_kind = defaultdict(list), defaultdict(lambda: defaultdict(list))
    for r in recs:
        v = float(r["metrics"][metric])
        by_level[r["level"]].append(v)
        by_kind[r.get("kind", "bring_me")][r["level"]].append(v)

    def pct(x):
        return "–" if x is None else f"{100 * x:.1f}"
    levels = [pct(sum(by_level[lv]) / len(by_level[lv]) if by_level[lv] else None) for lv in (1, 2, 3, 4)]
    every = [v for vs in by_level.values() for v in vs]
    kinds = [pct(weighted(by_kind[k], (1, 2, 3, 4))) for k in KINDS]
    agent = recs[0]["agent"] if recs else path
    return f"| `{agent}` | " + " | ".join(levels + [pct(sum(every) / len(every) if every else None)] + kinds) + " |"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("files", nargs="+", help="eval --out prediction files (JSONL)")
    p.add_argument("--metric", default="success_at_demo")
    args = p.parse_args(argv)
    print("| agent | L1 | L2 | L3 | L4 | all | bring_me | move_to | change_state |")
    print("|---|---|---|---|---|---|---|---|---|")
    for f in args.files:
        print(table_row(f, args.metric))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
