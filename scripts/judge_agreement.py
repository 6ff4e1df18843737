#!/usr/bin/env python3
"""Our one-shot judge against the benchmark's own, episode by episode.

1. Judge a predictions file (``eval --out``, or any JSONL of {"episode", "actions"}) with the project's engine
   (`evaluation.loop.simulate`: the engine's replay against the episode's task), into a JSONL of
   {"episode", "success", "success_40", "success_step"} (score.py's fields):

       python scripts/judge_agreement.py judge --episodes DIR --pred P.jsonl --out OURS.jsonl

2. Compare that (or an ``eval --out`` file's metrics) with the benchmark's judgement of the same predictions
   (``score.py --out PER.jsonl``, run in the benchmark's environment, ../shared/tools/hmt-env):

       python scripts/judge_agreement.py compare OURS.jsonl PER.jsonl

   Prints how many episodes both judged and every disagreement; exit status 0 when they agree on all of them.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def _rows(path):
    with open(path) as fh:
        return {d["episode"]: d for d in map(json.loads, fh) if isinstance(d, dict) and "episode" in d}


def _verdict(row: dict) -> tuple[bool, bool]:
    if "metrics" in row:  # an eval --out line
        m = row["metrics"] or {}
        return bool(m.get("success_at_demo")), bool(m.get("success_at_40"))
    return bool(row["success"]), bool(row["success_40"])


def judge(episodes: str, pred: str, out: str) -> int:
    from symbolic_fiser.episode import load_episode
    from symbolic_fiser.evaluation.loop import STEP_LIMIT, simulate
    rows = _rows(pred)
    with open(out, "w") as fh:
        for name, row in rows.items():
            ep = load_episode(Path(episodes) / name)
            o = simulate(ep, [str(a) for a in row.get("actions") or []], limit=STEP_LIMIT)
            fh.write(json.dumps({"episode": name, "kind": ep.truth.kind, "success_step": o.success_step,
                                 "success": o.success_at_demo, "success_40": o.success_at_40}) + "\n")
    print(f"judged {len(rows)} episodes into {out}")
    return 0


def compare(ours: str, theirs: str) -> int:
    a, b = _rows(ours), _rows(theirs)
    both = sorted(set(a) & set(b))
    differ = [e for e in both if _verdict(a[e]) != _verdict(b[e])]
    only = sorted(set(a) ^ set(b))
    wins = sum(_verdict(a[e])[0] for e in both), sum(_verdict(b[e])[0] for e in both)
    print(f"{ours} vs {theirs}: {len(both)} episodes judged by both, {len(differ)} disagree, {len(only)} in one "
          f"only; success within the demo length: ours {wins[0]}, the benchmark's {wins[1]}")
    for e in differ[:20]:
        print(f"  {e}: ours {_verdict(a[e])}, the benchmark's {_verdict(b[e])}")
    return 1 if differ or only else 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    j = sub.add_parser("judge")
    j.add_argument("--episodes", required=True)
    j.add_argument("--pred", required=True)
    j.add_argument("--out", required=True)
    c = sub.add_parser("compare")
    c.add_argument("ours")
    c.add_argument("theirs")
    args = ap.parse_args(argv)
    if args.cmd == "judge":
        return judge(args.episodes, args.pred, args.out)
    return compare(args.ours, args.theirs)


if __name__ == "__main__":
    sys.exit(main())
