"""Evaluate the reranker against the symbolic listener's own choice, by level, on clean or paraphrased sentences.

    python3 benchmarks/eval_reranker.py PATH... [--weights FILE] [--paraphrase SEED] [--limit N] [--json out.json]

For each episode: candidates from the fiser stages (`FiserCandidates`: plan recognition, pragmatic listener,
planner), then two choices: the listener's top candidate (`listener`; a stand-in for the `fiser` agent, which
was not on main when this was written: its tie rule may differ) and the reranker's (`reranker`). Each choice is
planned with the breadth-first planner and run in the simulator; reported per level: success within the demo
length and object accuracy (chosen object in A(m)), plus how often the reranker changed the choice. With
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
    a = ap.parse_args()
    rr = load_default(a.weights)
    fc = FiserCandidates()
    files = collect_paths(a.paths)[:a.limit]
    rows = []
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
            choices["reranker"] = cands[int(np.argmax(rr.score(RerankExample(obs.sentence, cands))))].name
            t_rr.append((time.perf_counter() - t) * 1000)
        else:
            choices["reranker"] = None
        for k, target in choices.items():
            plan = plan_handover(obs.world, [target]) if target else None
            out = simulate(ep, plan.actions if plan else [])
            row[k] = {"target": target, "object": target in meant, "success": out.success_at_demo}
        rows.append(row)
        bar.update()
    bar.close()
    summary = {"paths": a.paths, "paraphrase": a.paraphrase, "n": len(rows),
               "reranker_ms": {"median": float(np.median(t_rr)), "p95": float(np.percentile(t_rr, 95))} if t_rr else None}
    print(f"{'level':>6} {'n':>5} | {'listener succ':>13} {'reranker succ':>13} | {'listener obj':>12} "
          f"{'reranker obj':>12} | changed")
    for lv in ("1", "2", "3", "4", "all"):
        sel = [r for r in rows if lv == "all" or str(r["level"]) == lv]
        if not sel:
            continue
        s = {k: {m: float(np.mean([r[k][m] for r in sel])) for m in ("success", "object")} for k in ("listener", "reranker")}
        s["n"] = len(sel)
        s["changed"] = float(np.mean([r["listener"]["target"] != r["reranker"]["target"] for r in sel]))
        summary[lv] = s
        print(f"{lv:>6} {len(sel):5d} | {s['listener']['success']:13.3f} {s['reranker']['success']:13.3f} | "
              f"{s['listener']['object']:12.3f} {s['reranker']['object']:12.3f} | {s['changed']:.3f}")
    if t_rr:
        print(f"reranker scoring: median {summary['reranker_ms']['median']:.2f} ms, p95 {summary['reranker_ms']['p95']:.2f} ms per episode")
    if a.json:
        Path(a.json).write_text(json.dumps({"summary": summary, "rows": rows}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
