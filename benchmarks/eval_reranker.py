"""Evaluate the reranker against the symbolic listener's own choice, by level, on clean or paraphrased sentences.

    python3 benchmarks/eval_reranker.py PATH... [--weights FILE] [--paraphrase SEED] [--limit N] [--json out.json]

For each episode: candidates from the fiser stages (`FiserCandidates`: the `fiser` agent's plan recognition,
listener context, pragmatic listener and near-tie choice), then two choices: the first candidate, which is the
`fiser` agent's own choice (`listener` below), and the reranker's (`reranker@margin`). Each choice is
planned with the breadth-first planner and run in the simulator; reported per level: success within the demo
length and object accuracy (chosen object in A(m)), plus how often the reranker changed the choice.
`--margins 0,0.2,...` also reports gated variants (the reranker overrides the listener only when its top
candidate's probability beats the listener choice's by more than the margin); choose a margin on generated
validation episodes, never on the dev set. With
`--paraphrase SEED` every sentence is first replaced by `paraphrase(sentence, Random(f"{SEED}:{file}"))`. Truth
is read only to score.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import random
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.evaluation.loop import collect_paths, simulate  # noqa: E402
from symbolic_fiser.evaluation.progress import Progress  # noqa: E402
from symbolic_fiser.language.reranker.agent import load_default  # noqa: E402
from symbolic_fiser.language.reranker.data import RerankExample  # noqa: E402
from symbolic_fiser.language.reranker.fiser_candidates import FiserCandidates  # noqa: E402
from symbolic_fiser.language.reranker.paraphrase import paraphrase  # noqa: E402
from symbolic_fiser.planning.bfs import plan_handover  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--weights")
    ap.add_argument("--paraphrase", type=int, default=None, metavar="SEED")
    ap.add_argument("--limit", type=int)
    ap.add_argument("--json")
    ap.add_argument("--margins", default="0",
                    help="comma-separated override margins: the reranker replaces the listener's choice only when "
                         "its probability beats the listener choice's by more than the margin (default 0)")
    a = ap.parse_args()
    rr = load_default(a.weights)
    fc = FiserCandidates()
    files = collect_paths(a.paths)[:a.limit]
    rows = []
    margins = [float(x) for x in a.margins.split(",")]
    bar = Progress(len(files), label="eval-reranker")
    t_rr = []
    for f in files:
        ep = load_episode(f)
        obs = ep.observation
        if a.paraphrase is not None:
            obs = dataclasses.replace(obs, sentence=paraphrase(obs.sentence, random.Random(f"{a.paraphrase}:{f.name}")))
        cands = fc(obs)
        meant = set(ep.truth.meant)
        row = {"episode": f.name, "level": ep.truth.level, "sentence": obs.sentence, "n": len(cands)}
        choices = {"listener": cands[0].name if cands else None}
        if cands:
            t = time.perf_counter()
            p = rr.probabilities(RerankExample(obs.sentence, cands))
            t_rr.append((time.perf_counter() - t) * 1000)
            best = int(np.argmax(p))
            for m in margins:
                choices[f"reranker@{m:g}"] = cands[best if p[best] - p[0] > m or best == 0 else 0].name
        else:
            for m in margins:
                choices[f"reranker@{m:g}"] = None
        done = {}
        for k, target in choices.items():
            if target not in done:
                plan = plan_handover(obs.world, [target]) if target else None
                done[target] = simulate(ep, plan.actions if plan else []).success_at_demo
            row[k] = {"target": target, "object": target in meant, "success": done[target]}
        rows.append(row)
        bar.update()
    bar.close()
    summary = {"paths": a.paths, "paraphrase": a.paraphrase, "n": len(rows),
               "reranker_ms": {"median": float(np.median(t_rr)), "p95": float(np.percentile(t_rr, 95))} if t_rr else None}
    for k in ["listener"] + [f"reranker@{m:g}" for m in margins]:
        print(f"{k}: success within the demo length / object accuracy / changed, by level")
        for lv in ("1", "2", "3", "4", "all"):
            sel = [r for r in rows if lv == "all" or str(r["level"]) == lv]
            if not sel:
                continue
            s = {m: float(np.mean([r[k][m] for r in sel])) for m in ("success", "object")}
            s["n"] = len(sel)
            s["changed"] = float(np.mean([r["listener"]["target"] != r[k]["target"] for r in sel]))
            summary.setdefault(k, {})[lv] = s
            print(f"  level {lv:>3} n {len(sel):4d}: {s['success']:.3f} / {s['object']:.3f} / {s['changed']:.3f}")
    if t_rr:
        print(f"reranker scoring: median {summary['reranker_ms']['median']:.2f} ms, p95 {summary['reranker_ms']['p95']:.2f} ms per episode")
    if a.json:
        Path(a.json).write_text(json.dumps({"summary": summary, "rows": rows}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
