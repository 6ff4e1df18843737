"""Check that a change to an agent leaves its decisions unchanged (for speed work).

Two sub-commands:

    python3 benchmarks/decision_diff.py predictions A.jsonl B.jsonl [--summary A.json B.json]
        compare two `eval --out` predictions files episode by episode (target and actions), and, with
        --summary, the summary metrics of two `eval --json` files level by level.
    python3 benchmarks/decision_diff.py dump PATH --out decisions.jsonl [--agent fiser] [--limit N]
        run the agent on the episodes under PATH and write one line per episode: target, actions and the whole
        Decision.info except the timing (so posterior, listener and task digests can be compared too).
    python3 benchmarks/decision_diff.py info A.jsonl B.jsonl [--tol 1e-12]
        compare two dumps: target and actions exactly, every number in info within a relative `--tol`
        (0 = exactly), every other value exactly; prints the first differences.

Exit code 0 when equal, 1 when something differs.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

SUMMARY_KEYS = ("success_at_demo", "success_at_40", "qsvo_accuracy", "goal_top1", "goal_top5",
                "useful_precision", "useful_recall", "object_accuracy", "qsvo_accuracy_sentence",
                "goal_top1_sentence", "fail_goal", "fail_object", "fail_plan", "fail_sentence")


def _lines(path) -> dict[str, dict]:
    out = {}
    with open(path) as f:
        for line in f:
            if line.strip():
                row = json.loads(line)
                out[row["episode"]] = row
    return out


def compare_predictions(a: dict, b: dict) -> list[str]:
    diffs = []
    for ep in sorted(set(a) | set(b)):
        if ep not in a or ep not in b:
            diffs.append(f"{ep}: only in {'A' if ep in a else 'B'}")
            continue
        for k in ("target", "actions"):
            if a[ep].get(k) != b[ep].get(k):
                diffs.append(f"{ep}: {k} {a[ep].get(k)!r} != {b[ep].get(k)!r}")
    return diffs


def compare_summaries(a: dict, b: dict) -> list[str]:
    diffs = []
    for level in sorted(set(a["levels"]) | set(b["levels"])):
        la, lb = a["levels"].get(level, {}), b["levels"].get(level, {})
        for k in ("n",) + SUMMARY_KEYS:
            if la.get(k) != lb.get(k):
                diffs.append(f"level {level}: {k} {la.get(k)!r} != {lb.get(k)!r}")
    return diffs


def _walk(x, y, tol: float, path: str, out: list[str]) -> None:
    if isinstance(x, dict) and isinstance(y, dict):
        for k in sorted(set(x) | set(y), key=str):
            if k not in x or k not in y:
                out.append(f"{path}.{k}: only in {'A' if k in x else 'B'}")
            else:
                _walk(x[k], y[k], tol, f"{path}.{k}", out)
    elif isinstance(x, list) and isinstance(y, list):
        if len(x) != len(y):
            out.append(f"{path}: length {len(x)} != {len(y)}")
        for i, (u, v) in enumerate(zip(x, y)):
            _walk(u, v, tol, f"{path}[{i}]", out)
    elif isinstance(x, float) or isinstance(y, float):
        if not (isinstance(x, (int, float)) and isinstance(y, (int, float))) or isinstance(x, bool) \
                or isinstance(y, bool):
            out.append(f"{path}: {x!r} != {y!r}")
        elif not (x == y or math.isclose(x, y, rel_tol=tol, abs_tol=tol)):
            out.append(f"{path}: {x!r} != {y!r}")
    elif x != y:
        out.append(f"{path}: {x!r} != {y!r}")


def compare_info(a: dict, b: dict, tol: float) -> tuple[list[str], int]:
    diffs, episodes = [], 0
    for ep in sorted(set(a) | set(b)):
        if ep not in a or ep not in b:
            diffs.append(f"{ep}: only in {'A' if ep in a else 'B'}")
            episodes += 1
            continue
        here: list[str] = []
        _walk(a[ep], b[ep], tol, ep, here)
        episodes += bool(here)
        diffs += here
    return diffs, episodes


def dump(path: str, out: str, agent_name: str, limit: int | None) -> None:
    from symbolic_fiser.agents.registry import get
    from symbolic_fiser.episode import load_episode

    agent = get(agent_name)
    files = sorted(Path(path).glob("*.json"))[:limit]
    with open(out, "w") as f:
        for p in files:
            ep = load_episode(p)
            d = agent.act(ep.observation, ep.truth if agent.privileged else None)
            info = {k: v for k, v in d.info.items() if k != "ms"}
            f.write(json.dumps({"episode": p.name, "target": d.target, "actions": d.actions, "info": info},
                               sort_keys=True) + "\n")
    print(f"wrote {len(files)} decisions to {out}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("predictions")
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--summary", nargs=2, metavar=("A_JSON", "B_JSON"))
    d = sub.add_parser("dump")
    d.add_argument("path")
    d.add_argument("--out", required=True)
    d.add_argument("--agent", default="fiser")
    d.add_argument("--limit", type=int)
    i = sub.add_parser("info")
    i.add_argument("a")
    i.add_argument("b")
    i.add_argument("--tol", type=float, default=0.0)
    args = ap.parse_args(argv)

    if args.cmd == "dump":
        dump(args.path, args.out, args.agent, args.limit)
        return 0
    a, b = _lines(args.a), _lines(args.b)
    if args.cmd == "predictions":
        diffs = compare_predictions(a, b)
        print(f"{len(set(a) | set(b))} episodes: {len(diffs)} target/actions difference(s)")
        if args.summary:
            sa, sb = (json.loads(Path(x).read_text()) for x in args.summary)
            sd = compare_summaries(sa, sb)
            print(f"summary metrics: {len(sd)} difference(s)")
            diffs += sd
    else:
        diffs = compare_predictions(a, b)
        info_diffs, n_eps = compare_info({k: v["info"] for k, v in a.items()},
                                         {k: v["info"] for k, v in b.items()}, args.tol)
        print(f"{len(set(a) | set(b))} episodes: {len(diffs)} target/actions difference(s); "
              f"info differs (tol {args.tol:g}) on {n_eps} episode(s), {len(info_diffs)} value(s)")
        diffs += info_diffs
    for line in diffs[:20]:
        print("  " + line)
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())
