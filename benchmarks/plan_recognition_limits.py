"""How far plan recognition is from what the actions can tell: calibration, ceilings, and where the loss is.

    python3 benchmarks/plan_recognition_limits.py PATH [--limit N] [--json out.json]

PATH: a folder of episodes (generated, or the dev set for reporting). Per level:

* ``qsvo_post`` / ``top1_post``: the sub-goal QSVO and goal top-1 of `infer_goals` (actions only), as `eval`;
* ``qsvo_true_actions``: the QSVO read from the actions when the posterior is put on the TRUE goal: the ceiling
  of any predictor that sees only the actions and knew the goal (the meant object's sub-goal is a draw under it);
* ``qsvo_true_sentence``: the same with the sentence (the listener's P(object meant) given the true goal);
* ``qsvo_fiser`` / ``qsvo_tied``: the QSVO once the sentence is heard, by `fiser` and by `tied-goal-oracle`
  (the true goal and the goals the actions cannot tell from it);
* ``nats_class`` / ``nats_within``: mean −log P(true goal) split into −log P(the true goal's tie class) (what
  better plan recognition could still win) and −log P(true | its tie class) (exact ties: lost to any agent);
* ``fiser_expects`` / ``fiser_object``: the probability `fiser` itself gives its pick of being in A(m) within the
  step limit (its expected-success value), against how often the pick is in A(m): the whole pipeline's calibration.

Then a calibration table: the posterior's top-goal probability against how often that goal is the true one.
This script reads the truth to score; the agents never see it.
"""
from __future__ import annotations

import argparse
import json
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from symbolic_fiser import logic  # noqa: E402
from symbolic_fiser.agents.registry import get  # noqa: E402
from symbolic_fiser.agents.fiser import tied_goals, true_goal_index  # noqa: E402
from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.inference import infer_goals  # noqa: E402

BINS = ((0.0, 0.3), (0.3, 0.5), (0.5, 0.7), (0.7, 0.9), (0.9, 0.99), (0.99, 1.01))
COLUMNS = ("qsvo_post", "top1_post", "qsvo_true_actions", "qsvo_true_sentence", "qsvo_fiser", "qsvo_tied",
           "nats_class", "nats_within", "fiser_expects", "fiser_object")


def _top_qsvo(task: dict):
    q = task.get("qsvo") or []
    return tuple(q[0]["qsvo"]) if q else None


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("path")
    ap.add_argument("--limit", type=int)
    ap.add_argument("--json")
    ap.add_argument("--equal-orders", action="store_true",
                    help="the agents with ModelConfig.order_evidence off (reward tables' orders weighted equally)")
    args = ap.parse_args(argv)
    files = sorted(Path(args.path).glob("*.json"))[: args.limit]
    domain = logic.load_domain()
    opts = {"order_evidence": False} if args.equal_orders else {}
    fiser, tied, oracle = get("fiser", **opts), get("tied-goal-oracle", **opts), get("goal-oracle", **opts)
    rows = defaultdict(lambda: defaultdict(list))
    calib = []
    for f in files:
        ep = load_episode(f)
        truth = ep.truth
        true_goal = frozenset(logic.read_benchmark_goal(truth.goal))
        true_q = logic.read_benchmark_subgoal(truth.subgoal).qsvo
        post = infer_goals(ep.observation, domain)
        r: dict[str, float] = {}
        q = post.qsvo()
        r["qsvo_post"] = float(bool(q) and next(iter(q)) == true_q)
        mass = defaultdict(float)
        for g, p in zip(post.goals, post.probs):
            mass[frozenset(g.subgoals)] += float(p)
        best = max(mass, key=mass.get)
        r["top1_post"] = float(best == true_goal)
        calib.append((mass[best], best == true_goal))
        try:
            i = true_goal_index(post, truth)
        except ValueError:
            i = None
        if i is not None:
            point = np.zeros(len(post.goals))
            point[i] = 1.0
            on_true = post.reweighted(point)
            q = on_true.qsvo()
            r["qsvo_true_actions"] = float(next(iter(q)) == true_q)
            d = oracle.act(ep.observation, truth)
            table = d.info["listener"]["table"]
            meant = {row["object"]: row["pragmatic"] for row in table if row["pragmatic"] > 0}
            q = on_true.qsvo(meant=meant) if meant else q
            r["qsvo_true_sentence"] = float(next(iter(q)) == true_q)
            tie = tied_goals(post, i)
            p_class = float(np.sum(post.probs[tie]))
            p_true = sum(float(post.probs[k]) for k in tie if frozenset(post.goals[k].subgoals) == true_goal)
            r["nats_class"] = -np.log(max(p_class, 1e-12))
            r["nats_within"] = -np.log(max(p_true / p_class, 1e-12)) if p_class > 0 else 0.0
            r["qsvo_tied"] = float(_top_qsvo(tied.act(ep.observation, truth).info["task"]) == true_q)
        d = fiser.act(ep.observation)
        r["qsvo_fiser"] = float(_top_qsvo(d.info["task"]) == true_q)
        ranked = (d.info.get("decision") or {}).get("near_ties") or [{}]
        r["fiser_expects"] = float(ranked[0].get("value", ranked[0].get("score", 0.0)))
        r["fiser_object"] = float(d.target in set(truth.meant))
        for level in (str(truth.level), "all"):
            for k, v in r.items():
                rows[level][k].append(v)
    out = {"n": len(files), "levels": {}, "calibration": []}
    print(f"{'level':>5} {'n':>4} " + " ".join(f"{c:>18}" for c in COLUMNS))
    for level in ("1", "2", "3", "4", "all"):
        if level not in rows:
            continue
        vals = {c: (float(np.mean(rows[level][c])) if rows[level][c] else None) for c in COLUMNS}
        n = len(rows[level]["qsvo_post"])
        out["levels"][level] = dict(vals, n=n)
        print(f"{level:>5} {n:>4} " + " ".join(f"{v:18.3f}" if v is not None else f"{'-':>18}"
                                              for v in vals.values()))
    print("\ncalibration of the top goal (actions only):")
    tops = np.array([p for p, _ in calib])
    hits = np.array([h for _, h in calib], dtype=float)
    for lo, hi in BINS:
        s = (tops >= lo) & (tops < hi)
        if s.any():
            row = {"bin": [lo, min(hi, 1.0)], "n": int(s.sum()), "mean_p": float(tops[s].mean()),
                   "accuracy": float(hits[s].mean())}
            out["calibration"].append(row)
            print(f"  P(top) in [{lo:.2f}, {min(hi, 1.0):.2f}): n {row['n']:4d}  mean P {row['mean_p']:.3f}  "
                  f"true {row['accuracy']:.3f}")
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
