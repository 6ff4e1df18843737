"""Plan recognition over a goal space (default: the whole benchmark's 69 templates) on a folder of episodes of
every kind: goal top-1 / top-5 of the posterior (the truth `_goal`, read by logic/benchmark.py, compared as a set
of sub-goals), the truth's rank, by kind and by whether the human's actions include state changes; the number
of groundings; ms per episode for grounding and for `infer_goals` apart.

    python3 benchmarks/plan_recognition_full.py ../shared/data/hmt-full-dev [--space full] [--limit N] [--json F]

Reads the truth to score; the inference never sees it.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from collections import defaultdict
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from symbolic_fiser import logic  # noqa: E402
from symbolic_fiser.actions.human import STATE_EFFECTS  # noqa: E402
from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.inference import infer_goals  # noqa: E402


def score(ep, domain) -> dict:
    t0 = time.perf_counter()
    goals = logic.ground_all(domain, ep.observation.world)
    t1 = time.perf_counter()
    post = infer_goals(ep.observation, goals=goals)
    t2 = time.perf_counter()
    truth = frozenset(logic.read_benchmark_goal(ep.truth.goal))
    ranked = post._ranked()
    rank = next((r for r, i in enumerate(ranked) if frozenset(goals[i].subgoals) == truth), None)
    in_space = any(frozenset(g.subgoals) == truth for g in goals)
    return {"kind": ep.truth.kind,
            "states": any(a.verb in STATE_EFFECTS for a in ep.observation.actions),
            "goals": len(goals), "in_space": in_space, "rank": rank,
            "top1": rank == 0, "top5": rank is not None and rank < 5,
            "p_truth": float(post.probs[ranked[rank]]) if rank is not None else 0.0,
            "ms_ground": 1000 * (t1 - t0), "ms_infer": 1000 * (t2 - t1)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--space", default="full")
    ap.add_argument("--limit", type=int)
    ap.add_argument("--json")
    args = ap.parse_args(argv)
    files = []
    for p in map(Path, args.paths):
        files += sorted(p.glob("*.json")) if p.is_dir() else [p]
    files = files[: args.limit]
    domain = logic.load_domain().goal_space(args.space)
    rows = []
    for f in files:
        r = score(load_episode(f), domain)
        r["episode"] = f.name
        rows.append(r)
    groups = defaultdict(list)
    for r in rows:
        groups[r["kind"]].append(r)
        groups["state actions" if r["states"] else "no state action"].append(r)
        groups["all"].append(r)
    print(f"goal space {args.space!r}: {len(domain.templates)} templates")
    print(f"{'group':>16} {'n':>4} {'top1':>6} {'top5':>6} {'in space':>8} {'goals (median)':>14}")
    for name in ("bring_me", "move_to", "change_state", "state actions", "no state action", "all"):
        g = groups.get(name)
        if not g:
            continue
        print(f"{name:>16} {len(g):>4} {sum(r['top1'] for r in g) / len(g):>6.3f} "
              f"{sum(r['top5'] for r in g) / len(g):>6.3f} {sum(r['in_space'] for r in g) / len(g):>8.3f} "
              f"{statistics.median(r['goals'] for r in g):>14.0f}")
    for key in ("ms_ground", "ms_infer"):
        xs = sorted(r[key] for r in rows)
        print(f"{key}: median {statistics.median(xs):.1f}, p95 {xs[int(0.95 * (len(xs) - 1))]:.1f}, "
              f"max {xs[-1]:.1f}")
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
