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
    p.add_argument("--metric", default=None,
                   help="a per-episode metric (default success_at_demo; for `eval --game` files success). A 0/1 "
                        "metric: the discordant episodes and McNemar's test; any other (the game's score, steps): "
                        "the means and the sign test on the per-episode differences")
    p.add_argument("--names", nargs=2, metavar=("NAME_A", "NAME_B"), default=("A", "B"))
    p.set_defaults(func=run)


def _is_game_file(path: str) -> bool:
    import json
    with open(path) as fh:
        for line in fh:
            if line.strip():
                return "game" in json.loads(line)
    return False


def run(args) -> int:
    from ..evaluation.paired import (compare, compare_values, format_rows, format_value_rows, is_binary,
                                     read_values)
    try:
        metric = args.metric or ("success" if _is_game_file(args.a) else "success_at_demo")
        a, b = read_values(args.a, metric), read_values(args.b, metric)
    except (OSError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if is_binary(a, b):
        rows = compare({e: (lv, bool(v)) for e, (lv, v) in a.items()},
                       {e: (lv, bool(v)) for e, (lv, v) in b.items()})
        print(format_rows(rows, *args.names))
    else:
        print(format_value_rows(compare_values(a, b), *args.names))
    only = len(set(a) ^ set(b))
    if only:
        print(f"{only} episode(s) scored in only one file were left out", file=sys.stderr)
    return 0
