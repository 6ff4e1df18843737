"""Benchmark: milliseconds per episode for the numpy reranker (issue 6 target: at most 5 ms per episode).

    python3 benchmarks/bench_reranker.py [--weights FILE] [--candidates 5,8,10] [--n 300]

Times `NumpyReranker.score(example)` (tokenise, encode, forward) on episode-sized examples: real dev episodes'
worlds and sentences with the placeholder candidate function, cut to each candidate count (falls back to
synthetic examples when ../shared is absent). Without --weights, random weights of the default architecture
(the time does not depend on the values). One core: OMP/BLAS threads are set to 1.
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from symbolic_fiser.language.reranker import NumpyReranker, RerankExample, Tokenizer  # noqa: E402
from symbolic_fiser.language.reranker.model import DEFAULT_CONFIG, param_shapes  # noqa: E402
from symbolic_fiser.language.reranker.toy import colour_task  # noqa: E402

DEV = Path(os.environ.get("SYMBOLIC_FISER_SHARED", ROOT.parent / "shared")) / "data" / "hmt-v2-dev"


def examples(n: int) -> tuple[list[RerankExample], str]:
    files = sorted(DEV.glob("*.json"))[:n] if DEV.is_dir() else []
    if not files:
        return colour_task(n, seed=0, n_candidates=10), "synthetic colour task"
    from symbolic_fiser.language.reranker.episodes import literal_candidates
    from symbolic_fiser.episode import load_episode
    out = []
    for f in files:
        obs = load_episode(f).observation
        c = literal_candidates(obs, max_candidates=10)
        if c:
            out.append(RerankExample(obs.sentence, c, None, episode=f.name))
    return out, f"{len(out)} dev episodes (placeholder candidates; labels not read)"


def random_reranker(words) -> NumpyReranker:
    tok = Tokenizer.build(words)
    rng = np.random.default_rng(0)
    params = {k: rng.normal(size=s).astype(np.float32) * 0.1 for k, s in param_shapes(DEFAULT_CONFIG, len(tok)).items()}
    params["feat_std"] = np.ones_like(params["feat_std"])
    return NumpyReranker(params, tok.vocab, DEFAULT_CONFIG)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--weights")
    ap.add_argument("--candidates", default="5,8,10")
    ap.add_argument("--n", type=int, default=300)
    args = ap.parse_args()
    exs, source = examples(args.n)
    rr = NumpyReranker.load(args.weights) if args.weights else random_reranker(
        w for e in exs for c in e.candidates for w in c.description_tokens)
    print(f"reranker: {rr.n_parameters} parameters, vocabulary {len(rr.tokenizer)}; data: {source}")
    for k in (int(x) for x in args.candidates.split(",")):
        cut = [RerankExample(e.sentence, e.candidates[:k], None) for e in exs if len(e.candidates) >= min(k, 2)]
        for e in cut[:20]:
            rr.score(e)  # warm up
        times = []
        for e in cut:
            t = time.perf_counter()
            rr.score(e)
            times.append((time.perf_counter() - t) * 1000)
        mean_c = statistics.mean(len(e.candidates) for e in cut)
        print(f"up to {k:2d} candidates (mean {mean_c:.1f}): median {statistics.median(times):.2f} ms, "
              f"p95 {np.percentile(times, 95):.2f} ms per episode over {len(cut)} examples")
    return 0


if __name__ == "__main__":
    sys.exit(main())
