"""`symbolic-fiser compare A.jsonl B.jsonl`: two agents' `eval --out` files, episode by episode."""
from __future__ import annotations

import sys


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "compare", help="paired comparison of two eval --out files (discordant episodes, sign test)",
        description="Compare two `eval --out` prediction files on the episodes both scored: per level, each "
                    "agent's success, the episodes only one of them solves, and the exact two-sided sign test "
                    "(McNemar) on those.")
    p.add_argument("a", metavar="A.jsonl")
    p.add_argument("b", metavar="B.jsonl")
    p.add_argument("--metric", default="success_at_demo", help="a per-episode 0/1 metric (default success_at_demo)")
    p.add_argument("--names", nargs=2, metavar=("NAME_A", "NAME_B"), default=("A", "B"))
    p.set_defaults(func=run)


def run(args) -> int:
    from ..evaluation.paired import compare, format_rows, read_predictions
    try:
        a, b = read_predictions(args.a, args.metric), read_predictions(args.b, args.metric)
    except (OSError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    rows = compare(a, b)
    print(format_rows(rows, *args.names))
    only = len(set(a) ^ set(b))
    if only:
        print(f"{only} episode(s) scored in only one file were left out", file=sys.stderr)
    return 0
