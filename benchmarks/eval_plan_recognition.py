"""Plan recognition on a folder of episodes: qsvo_accuracy, goal_top1, goal_top5, useful_precision/recall by
level, and ms per episode for infer_goals (grounding excluded and reported apart).

    python3 benchmarks/eval_plan_recognition.py ../shared/data/hmt-v2-dev [--limit N] [--json out.json]

This script reads the truth to score; the inference never sees it.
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

from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.evaluation.plan_metrics import metrics_from_digest, plan_digest  # noqa: E402
from symbolic_fiser.inference import infer_goals  # noqa: E402
from symbolic_fiser import logic  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--limit", type=int)
    ap.add_argument("--json")
    ap.add_argument("--failures", type=int, default=0, help="print this many qsvo/top5 failures")
    ap.add_argument("--listener", action="store_true",
                    help="also score qsvo given the sentence: qsvo(meant=the pragmatic listener's P(object))")
    ap.add_argument("--diag-au", action="store_true",
                    help="diagnostic only: also score qsvo(meant=uniform over the file's A(u)), a stand-in for "
                         "a literal listener (reads truth: not a metric of the agent)")
    args = ap.parse_args(argv)
    files = []
    for p in args.paths:
        p = Path(p)
        files += sorted(p.glob("*.json")) if p.is_dir() else [p]
    files = [f for f in files if f.name != "README.md"][: args.limit]
    domain = logic.load_domain()
    rows = defaultdict(lambda: defaultdict(list))
    t_infer, t_ground = [], []
    shown = 0
    for f in files:
        ep = load_episode(f)
        t0 = time.perf_counter()
        goals = logic.ground_all(domain, ep.observation.world)
        t1 = time.perf_counter()
        post = infer_goals(ep.observation, goals=goals)
        m = metrics_from_digest(plan_digest(post), ep.truth)
        t2 = time.perf_counter()
        if args.listener:
            from symbolic_fiser.language import listen_observation
            res = listen_observation(ep.observation, post)
            meant = {x: float(p) for x, p in zip(res.names, res.pragmatic) if p > 0}
            m2 = metrics_from_digest(plan_digest(post, meant=meant), ep.truth)
            m["qsvo_with_listener"] = m2["qsvo_accuracy"]
        if args.diag_au:
            au = ep.truth.in_utterance
            q = post.qsvo(meant={x: 1.0 / len(au) for x in au}) if au else post.qsvo()
            m["diag_qsvo_given_AU"] = float(next(iter(q)) == logic.read_benchmark_subgoal(ep.truth.subgoal).qsvo)
        t_ground.append(1000 * (t1 - t0))
        t_infer.append(1000 * (t2 - t1))
        for level in (str(ep.truth.level), "all"):
            for k, v in m.items():
                if v is not None:
                    rows[level][k].append(v)
        if shown < args.failures and (m["qsvo_accuracy"] == 0 or m["goal_top5"] == 0):
            shown += 1
            print(f"-- {f.name}: qsvo {m['qsvo_accuracy']} top5 {m['goal_top5']}  truth sub {ep.truth.subgoal}")
            print("   truth goal", ep.truth.goal)
            for g, p in post.top(5):
                print(f"   {p:.3f} {g.key}")
            print("   qsvo", list(post.qsvo().items())[:3])
    names = ["qsvo_accuracy", "goal_top1", "goal_top5", "useful_precision", "useful_recall"]
    if args.listener:
        names.append("qsvo_with_listener")
    if args.diag_au:
        names.append("diag_qsvo_given_AU")
    out = {"n": len(files), "levels": {}}
    print(f"{'level':>5} {'n':>4} " + " ".join(f"{n:>16}" for n in names))
    for level in ["1", "2", "3", "4", "all"]:
        if level not in rows:
            continue
        r = rows[level]
        vals = {n: (sum(r[n]) / len(r[n]) if r[n] else None) for n in names}
        out["levels"][level] = dict(vals, n=len(r["goal_top5"]))
        print(f"{level:>5} {len(r['goal_top5']):>4} " + " ".join(
            f"{v:16.3f}" if v is not None else f"{'-':>16}" for v in vals.values()))
    out["ms_infer"] = {"median": statistics.median(t_infer), "p95": sorted(t_infer)[int(0.95 * len(t_infer))]}
    out["ms_ground"] = {"median": statistics.median(t_ground)}
    print(f"infer_goals ms/episode: median {out['ms_infer']['median']:.1f}, p95 {out['ms_infer']['p95']:.1f}; "
          f"grounding median {out['ms_ground']['median']:.1f}")
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
