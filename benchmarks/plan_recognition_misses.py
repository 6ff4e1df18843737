"""Why `fiser` fails where `goal-oracle` succeeds: the episodes of two `eval --out` files (fiser's first, the
goal-oracle's second, same folder) that only the goal-oracle solves, bucketed by what plan recognition made of
them (reads the truth: a diagnostic, never part of an agent).

    python3 benchmarks/plan_recognition_misses.py DIR FISER.jsonl GOAL_ORACLE.jsonl [--space full] [--list] [--bound]

Buckets: *right goal, wrong pair* (the actions' top goal is the truth: the listener or the decision lost it);
otherwise the wrong top goal, split by whether the truth is in the top 5, whether the top goal is another filling
of the truth's template, and what separates them: *tie* (prior and likelihood within 0.05 nats: the actions
cannot tell them apart), *prior* (the likelihood is within 0.05 nats, the prior decides: fewer fillings), *end*
(the last action's term, which holds the cut-off rule and the trailing walk, decides), *action* (an earlier
action's term decides: a pick, put or state action the truth explains worse).

`--bound` adds, per level and kind (levels weighted 31 / 438 / 170 / 29 within a kind), fiser's gap to the
goal-oracle and the gap left if fiser also solved every *misfit* episode (a wrong top goal under which the truth is
less than half as likely as the top goal) and every *right goal, wrong pair* one, while still losing the *ties*
and the near coin flips (the truth at least half as likely as the top goal: information the actions do not
carry under the model). `--from-list F` reads the rows of an earlier `--list` run instead of recomputing them.
"""
from __future__ import annotations

import math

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


LEVEL_WEIGHTS = {1: 31, 2: 438, 3: 170, 4: 29}


def category(row: dict) -> str:
    """tie, flip (the truth at least half as likely as the top goal), misfit, or pair (right goal, wrong pair)."""
    if row["bucket"].startswith("right goal"):
        return "pair"
    if "dlik" not in row:
        return "other"
    if row["bucket"].endswith(("tie", "prior")):
        return "tie"
    return "flip" if math.exp(-(row["dlik"] + row["dprior"])) >= 0.5 else "misfit"


def _rate(rows, won=frozenset()) -> float:
    return 100.0 * sum(r["metrics"]["success_at_demo"] or (r["episode"] in won) for r in rows) / len(rows)


def _cell(res: dict, kind: str | None, level: int | None):
    return [r for r in res.values() if (kind is None or r["kind"] == kind) and (level is None or r["level"] == level)]


def _weighted(res: dict, kind: str, won=frozenset()) -> float:
    parts = [(w, _rate(_cell(res, kind, lv), won)) for lv, w in LEVEL_WEIGHTS.items() if _cell(res, kind, lv)]
    return sum(w * x for w, x in parts) / sum(w for w, _ in parts)


def bound(f: dict, o: dict, rows: list) -> None:
    """Print each cell's categories, its gap and the gap if every misfit and pair episode were won."""
    won = frozenset(r["episode"] for r in rows if category(r) in ("misfit", "pair"))
    both = {e: f[e] for e in f if e in o}
    print("cell           n  tie flip misfit pair   gap  gap if misfits and pairs won")
    for lv in sorted({r["level"] for r in both.values()}):
        cats = Counter(category(r) for r in rows if r["level"] == lv)
        fc, oc = _cell(both, None, lv), _cell(o, None, lv)
        gap = _rate(oc) - _rate(fc)
        print(f"level {lv:<6} {len(fc):>4} {cats['tie']:>4} {cats['flip']:>4} {cats['misfit']:>6} {cats['pair']:>4} "
              f"{gap:5.1f}  {_rate(oc) - _rate(fc, won):5.1f}")
    for kind in sorted({r["kind"] for r in both.values()}):
        cats = Counter(category(r) for r in rows if r["kind"] == kind)
        ob = {e: o[e] for e in both}
        gap = _weighted(ob, kind) - _weighted(both, kind)
        print(f"{kind:<12} {len(_cell(both, kind, None)):>4} {cats['tie']:>4} {cats['flip']:>4} {cats['misfit']:>6} "
              f"{cats['pair']:>4} {gap:5.1f}  {_weighted(ob, kind) - _weighted(both, kind, won):5.1f}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("folder")
    ap.add_argument("fiser")
    ap.add_argument("oracle")
    ap.add_argument("--space", default="full")
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--bound", action="store_true")
    ap.add_argument("--from-list", help="the rows of an earlier --list run (not recomputed)")
    args = ap.parse_args(argv)
    f, o = _load(args.fiser), _load(args.oracle)
    misses = sorted(e for e in f if e in o and not f[e]["metrics"]["success_at_demo"]
                    and o[e]["metrics"]["success_at_demo"])
    rows = []
    if args.from_list:
        saved = [json.loads(x) for x in Path(args.from_list).read_text().splitlines() if x.startswith("{")]
        rows = [r for r in saved if r["episode"] in set(misses)]
    else:
        domain = logic.load_domain().goal_space(args.space)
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
    if args.bound:
        bound(f, o, rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
