"""How the useful (object, argument) pairs of the true goal (`inference.pair_rewards`) compare with the benchmark's
A(g) (`_useful_objects`), by kind: precision, recall, exact match, and whether A(m) is inside our useful set.

    python3 benchmarks/pair_rewards_check.py ../shared/data/hmt-full-dev [--space full]

A structure check (reads the truth; the agents never do): which pairs the benchmark counts as useful.
"""
from __future__ import annotations

import argparse
import json
import sys
from collections import defaultdict
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from symbolic_fiser import logic  # noqa: E402
from symbolic_fiser.episode import load_episode, read_episode_json  # noqa: E402
from symbolic_fiser.inference.likelihood import Trajectory  # noqa: E402
from symbolic_fiser.inference.pair_rewards import pair_rewards  # noqa: E402


class _Goal:
    def __init__(self, subgoals):
        self.subgoals = subgoals


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--show", type=int, default=0, help="print this many mismatches")
    args = ap.parse_args(argv)
    files = []
    for p in map(Path, args.paths):
        files += sorted(p.glob("*.json")) if p.is_dir() else [p]
    stats = defaultdict(lambda: defaultdict(float))
    shown = 0
    for f in files:
        ep = load_episode(f)
        raw = read_episode_json(f)
        kind = ep.truth.kind
        truth_g = {(n, a) for n, a in raw["_useful_objects"]}
        meant = {(n, a) for n, a in raw["_objects_in_meaning"]}
        goal = _Goal(logic.read_benchmark_goal(ep.truth.goal))
        model = Trajectory(ep.observation).models[-1]
        ours = set(pair_rewards(model, goal, kind).rewards)
        s = stats[kind]
        s["n"] += 1
        s["tp"] += len(ours & truth_g)
        s["ours"] += len(ours)
        s["truth"] += len(truth_g)
        s["exact"] += ours == truth_g
        s["meant_in"] += meant <= ours
        if ours != truth_g and shown < args.show:
            shown += 1
            print(f.name, "only ours:", sorted(ours - truth_g)[:6], "only A(g):", sorted(truth_g - ours)[:6])
    print(f"{'kind':>13} {'n':>4} {'precision':>9} {'recall':>7} {'exact':>6} {'A(m) in ours':>12}")
    for kind, s in stats.items():
        print(f"{kind:>13} {int(s['n']):>4} {s['tp'] / max(1, s['ours']):>9.3f} {s['tp'] / max(1, s['truth']):>7.3f} "
              f"{s['exact'] / s['n']:>6.3f} {s['meant_in'] / s['n']:>12.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
