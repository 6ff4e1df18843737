"""Cache, per episode, what a reranker gate needs, so gates can be swept without re-running fiser.

    python3 benchmarks/gate_cache.py GENERATED_DIR --out cache.jsonl [--paraphrase 1] [--jobs 2] [--weights FILE]
        [--candidates MODULE:FUNC]

For each episode, for the clean sentence and (always) the paraphrased one (`evaluation.loop.paraphrased`, the
exact sentences `eval --paraphrase SEED` gives the agents), one JSON line: the candidates (`FiserCandidates`,
first = fiser's target), the reranker's probabilities, the symbolic confidence signals (`gate.confidence`),
whether each candidate, handed over by the planner, succeeds within the demo length, and whether fiser's own
decision does. Truth is read only for the success column. Refuses paths inside ../shared (never select on it).
"""
from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.evaluation.loop import collect_paths, paraphrased, simulate  # noqa: E402
from symbolic_fiser.evaluation.progress import Progress  # noqa: E402
from symbolic_fiser.language.reranker.agent import load_default  # noqa: E402
from symbolic_fiser.language.reranker.data import FEATURE_NAMES, RerankExample  # noqa: E402
from symbolic_fiser.commands.train_reranker import load_candidate_fn  # noqa: E402
from symbolic_fiser.language.reranker.fiser_candidates import FiserCandidates  # noqa: E402
from symbolic_fiser.language.reranker.gate import confidence  # noqa: E402
from symbolic_fiser.planning.bfs import plan_handover  # noqa: E402

_state: dict = {}


def _init(weights, seed, candidates=None):
    fc = load_candidate_fn(candidates) if candidates else FiserCandidates()
    _state.update(fc=fc, rr=load_default(weights), seed=seed)


def _one(path: Path) -> list[dict]:
    fc, rr = _state["fc"], _state["rr"]
    base = load_episode(path)
    out = []
    for variant, ep in (("clean", base), ("para", paraphrased(base, _state["seed"]))):
        obs = ep.observation
        cands, decision = fc.propose(obs)
        row = {"episode": path.name, "level": ep.truth.level, "variant": variant, "sentence": obs.sentence,
               "fiser_target": decision.target,
               "fiser_success": bool(simulate(ep, list(decision.actions)).success_at_demo)}
        if cands:
            probs = rr.probabilities(RerankExample(obs.sentence, cands))
            succ = []
            for c in cands:
                plan = plan_handover(obs.world, [c.name])
                succ.append(bool(simulate(ep, plan.actions if plan else []).success_at_demo))
            row.update(names=[c.name for c in cands], probs=[float(p) for p in probs], success=succ,
                       features={n: [float(c.features[i]) for c in cands] for i, n in enumerate(FEATURE_NAMES)
                                 if n in ("listener_prob", "listener_ratio", "parse_failed")},
                       confidence=confidence(cands, decision.info).to_info(),
                       mode=(decision.info.get("listener") or {}).get("mode"))
        else:
            row.update(names=[], probs=[], success=[])
        out.append(row)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--out", required=True)
    ap.add_argument("--paraphrase", type=int, default=1, metavar="SEED")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--weights")
    ap.add_argument("--limit", type=int)
    ap.add_argument("--candidates", metavar="MODULE:FUNC", help="the candidate function (default: FiserCandidates, "
                    "fiser's candidates), as `train-reranker --candidates`")
    a = ap.parse_args()
    shared = (Path(__file__).resolve().parent.parent.parent / "shared").resolve()
    files = collect_paths(a.paths)[:a.limit]
    if any(shared in f.resolve().parents for f in files):
        print(f"refusing: {shared} is test data; cache generated validation episodes only", file=sys.stderr)
        return 2
    bar = Progress(len(files), label="gate-cache")
    with open(a.out, "w") as fh:
        if a.jobs > 1:
            with mp.get_context("fork").Pool(a.jobs, initializer=_init, initargs=(a.weights, a.paraphrase, a.candidates)) as pool:
                for rows in pool.imap(_one, files, chunksize=4):
                    for r in rows:
                        fh.write(json.dumps(r) + "\n")
                    bar.update()
        else:
            _init(a.weights, a.paraphrase, a.candidates)
            for f in files:
                for r in _one(f):
                    fh.write(json.dumps(r) + "\n")
                bar.update()
    bar.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
