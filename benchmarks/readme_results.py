"""The README's results tables, re-run: each agent's success by level and its plan-recognition figures, as
markdown rows, from `eval` runs whose prediction files are kept (and resumed) in `--out`.

    python3 benchmarks/readme_results.py ../shared/data/hmt-v2-dev --out runs/dev --agents fiser goal-oracle ...
    python3 benchmarks/readme_results.py ../shared/data/hmt-v2-dev --out runs/dev-para --paraphrase 1 --short

Rows: `| agent | L1 | L2 | L3 | L4 | all | object | QSVO (actions / sentence) | goal top-1 / top-5 |`
(`--short`: success only). Runs that are already complete in `--out` are read back, not run again.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from symbolic_fiser.evaluation.loop import LEVELS, collect_paths, summarize  # noqa: E402
from symbolic_fiser.evaluation.predictions import run_eval_into  # noqa: E402


def run(paths, agent: str, out: Path, jobs: int, paraphrase: int | None):
    out.parent.mkdir(parents=True, exist_ok=True)
    records, _ = run_eval_into(collect_paths(paths), agent, out, resume=True, jobs=jobs, progress=False,
                               paraphrase_seed=paraphrase)
    return summarize(records, agent)


def cell(block: dict, key: str, pct: bool = False) -> str:
    v = block.get(key)
    if v is None:
        return "–"
    return f"{100 * v:.1f}" if pct else f"{v:.3f}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--agents", nargs="+", required=True)
    ap.add_argument("--out", required=True, help="folder for the prediction files (kept; resumed)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--paraphrase", type=int, default=None)
    ap.add_argument("--short", action="store_true", help="success by level only")
    args = ap.parse_args(argv)
    for agent in args.agents:
        tag = agent if args.paraphrase is None else f"{agent}-para{args.paraphrase}"
        s = run(args.paths, agent, Path(args.out) / f"{tag}.jsonl", args.jobs, args.paraphrase)
        lv = s["levels"]
        row = [f"`{agent}`"] + [cell(lv[k], "success_at_demo", True) for k in (*LEVELS, "all")]
        if not args.short:
            a = lv["all"]
            q = f"{cell(a, 'qsvo_accuracy')} / {cell(a, 'qsvo_accuracy_sentence')}"
            g = f"{cell(a, 'goal_top1')} / {cell(a, 'goal_top5')}"
            if q == "– / –":
                q = "–"
            if g == "– / –":
                g = "–"
            row += [cell(a, "object_accuracy"), q, g]
        print("| " + " | ".join(row) + " |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
