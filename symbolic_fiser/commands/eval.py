"""`symbolic-fiser eval PATH... --agent NAME`: success by level over episode files or folders."""
from __future__ import annotations

import json
import sys


def register(subparsers) -> None:
    p = subparsers.add_parser("eval", help="evaluate an agent on episode files/folders",
                              description="Run an agent on episodes and report success by level "
                                          "(within the demo length, and within 40 steps).")
    p.add_argument("paths", nargs="+", metavar="PATH", help="episode JSON files or folders of them")
    p.add_argument("--agent", required=True, help="agent name (see `symbolic-fiser agents`)")
    p.add_argument("--jobs", type=int, default=1, help="worker processes (default 1)")
    p.add_argument("--limit", type=int, default=None, help="only the first N episodes")
    p.add_argument("--out", metavar="predictions.jsonl", help="write one JSON line per episode")
    p.add_argument("--json", metavar="summary.json", help="write the summary as JSON")
    p.add_argument("--paraphrase", type=int, metavar="SEED", default=None,
                   help="the agent hears a paraphrase of each sentence (seeded per file): robustness check")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--progress", dest="progress", action="store_true", default=None,
                   help="always show the progress bar on stderr (default: only on a terminal)")
    g.add_argument("--no-progress", dest="progress", action="store_false")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..agents import registry
    from ..evaluation import format_table, run_eval, summarize, write_predictions

    try:
        registry.entry(args.agent)
        records = run_eval(args.paths, args.agent, jobs=max(1, args.jobs), limit=args.limit, progress=args.progress,
                           paraphrase_seed=args.paraphrase)
    except (KeyError, FileNotFoundError) as e:
        print(f"error: {e.args[0] if e.args else e}", file=sys.stderr)
        return 2
    summary = summarize(records, args.agent)
    print(format_table(summary))
    for f in summary["failures"][:10]:
        print(f"failure: {f['episode']}: {f['error']}", file=sys.stderr)
    if len(summary["failures"]) > 10:
        print(f"... and {len(summary['failures']) - 10} more failures (see --json)", file=sys.stderr)
    if args.out:
        write_predictions(records, args.out)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(summary, fh, indent=2)
            fh.write("\n")
    return 0
