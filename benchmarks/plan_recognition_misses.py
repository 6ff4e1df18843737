"""Why `fiser` fails where `goal-oracle` succeeds: the episodes of two `eval --out` files (fiser's first, the
goal-oracle's second, same folder) that only the goal-oracle solves, bucketed by what plan recognition made of
them (reads the truth: a diagnostic, never part of an agent).

    python3 benchmarks/plan_recognition_misses.py DIR FISER.jsonl GOAL_ORACLE.jsonl [--space full] [--list]

Buckets: *right goal, wrong pair* (the actions' top goal is the truth: the listener or the decision lost it);
otherwise the wrong top goal, split by whether the truth is in the top 5, whether the top goal is another filling
of the truth's template, and what separates them: *tie* (prior and likelihood within 0.05 nats: the actions
cannot tell them apart), *prior* (the likelihood is within 0.05 nats, the prior decides: fewer fillings), *end*
(the last action's term, which holds the cut-off rule and the trailing walk, decides), *action* (an earlier
action's term decides: a pick, put or state action the truth explains worse).
"""
from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from symbolic_fiser import logic  # noqa: E402
from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.inference import infer_goals  # noqa: E402
from symbolic_fiser.inference.likelihood import ModelConfig, loglik_matrix  # noqa: E402

EPS = 0.05  # nats


def _load(path):
    rows = [json.loads(line) for line in Path(path).read_text().splitlines() if line.strip()]
    return {r["episode"]: r for r in rows}


def bucket(path: Path, domain) -> dict:
    ep = load_episode(path)
    goals = logic.ground_all(domain, ep.observation.world)
    post = infer_goals(ep.observation, goals=goals)
    truth = frozenset(logic.read_benchmark_goal(ep.truth.goal))
    ranked = post._ranked()
    ti = next((i for i in ranked if frozenset(goals[i].subgoals) == truth), None)
    if ti is None:
        return {"bucket": "truth not in the goal space"}
    rank = ranked.index(ti)
    if rank == 0:
        return {"bucket": "right goal, wrong pair", "rank": 0}
    top = ranked[0]
    where = "top 5" if rank < 5 else "beyond top 5"
    same = "same template" if goals[top].template_id == goals[ti].template_id else "other template"
    dprior = float(post.log_prior[top] - post.log_prior[ti])
    per = loglik_matrix([goals[top], goals[ti]], post.trajectory, post.config)
    diff = per[:, 0] - per[:, 1]
    dlik = float(diff.sum())
    if abs(dlik) < EPS:
        why = "tie" if abs(dprior) < EPS else "prior"
    else:
        why = "end" if abs(diff[-1]) >= np.abs(diff[:-1]).max(initial=0.0) else "action"
    return {"bucket": f"wrong goal ({where}, {same}): {why}", "rank": rank, "dprior": round(dprior, 2),
            "dlik": round(dlik, 2), "top": goals[top].key[:100], "truth": goals[ti].key[:100]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("folder")
    ap.add_argument("fiser")
    ap.add_argument("oracle")
    ap.add_argument("--space", default="full")
    ap.add_argument("--list", action="store_true")
    args = ap.parse_args(argv)
    f, o = _load(args.fiser), _load(args.oracle)
    misses = sorted(e for e in f if e in o and not f[e]["metrics"]["success_at_demo"]
                    and o[e]["metrics"]["success_at_demo"])
    domain = logic.load_domain().goal_space(args.space)
    rows = []
    for e in misses:
        r = bucket(Path(args.folder) / e, domain)
        r["episode"], r["kind"], r["level"] = e, f[e]["kind"], f[e]["level"]
        rows.append(r)
        if args.list:
            print(json.dumps(r))
    both = sum(1 for e in f if e in o)
    print(f"{len(misses)} episodes only the goal-oracle solves (of {both} both scored)")
    for name, n in Counter(r["bucket"] for r in rows).most_common():
        kinds = Counter(r["kind"] for r in rows if r["bucket"] == name)
        print(f"{n:>4}  {name}  ({', '.join(f'{k} {v}' for k, v in sorted(kinds.items()))})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
