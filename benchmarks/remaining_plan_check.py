"""How well the cut-off's remaining plan (`CostModel.plan_cost` of the true goal, in the world where the human
stopped) matches the generator's: len(`_possible_solution`) − actions done, on generated episodes (the project's
generator writes the human's whole plan there; on the benchmark's files it is the benchmark's plan). By whether
the goal asks for states, and per template.

    python3 benchmarks/remaining_plan_check.py DIR [DIR ...] [--by-template]

Reads the truth (the goal and the human's plan) to score; plan recognition never sees it.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
from collections import Counter, defaultdict
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from symbolic_fiser import logic  # noqa: E402
from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.inference.likelihood import Trajectory  # noqa: E402


class _Goal:
    def __init__(self, subgoals, tid):
        self.subgoals, self.key, self.template_id = tuple(subgoals), "truth", tid


def score(path: Path) -> dict:
    raw = json.loads(path.read_text())
    ep = load_episode(path)
    truth = logic.read_benchmark_goal(ep.truth.goal)
    est = Trajectory(ep.observation).models[-1].plan_cost(_Goal(truth, raw.get("goal_idx")))
    true = len(raw["_possible_solution"]) - len(raw["action_list"])
    states = any(s.subject_states or s.target_states for s in truth)
    return {"episode": path.name, "goal": raw.get("goal_idx"), "states": states, "d": est - true}


def _row(name, ds):
    c = Counter(ds)
    print(f"{name:>18} {len(ds):>5} {statistics.median(ds):>6.1f} {statistics.mean(ds):>6.2f} "
          f"{statistics.pstdev(ds):>5.2f} {statistics.mean(abs(d) for d in ds):>5.2f} "
          f"{c[0] / len(ds):>6.2f} {sum(v for k, v in c.items() if abs(k) <= 1) / len(ds):>6.2f}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--by-template", action="store_true")
    args = ap.parse_args(argv)
    files = []
    for p in map(Path, args.paths):
        files += sorted(p.glob("*.json")) if p.is_dir() else [p]
    rows = [score(f) for f in files]
    print("d = plan_cost(true goal) - the generator's remaining plan")
    print(f"{'group':>18} {'n':>5} {'median':>6} {'mean':>6} {'sd':>5} {'|d|':>5} {'d = 0':>6} {'|d|<=1':>6}")
    for name, keep in (("pick-and-place", lambda r: not r["states"]), ("with states", lambda r: r["states"]),
                       ("all", lambda r: True)):
        ds = [r["d"] for r in rows if keep(r)]
        if ds:
            _row(name, ds)
    if args.by_template:
        by = defaultdict(list)
        for r in rows:
            by[r["goal"]].append(r["d"])
        for g in sorted(by, key=lambda x: (x is None, x)):
            _row(f"goal {g}", by[g])
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
