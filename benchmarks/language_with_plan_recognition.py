"""Diagnostics: the listener with plan recognition's posterior as its context, on the dev episodes.

Per level: how often the listener's top object is in A(m) (``_objects_in_meaning``, read only to score), for
the prior alone, the literal listener L_0 and the pragmatic listener L_10, with both speaker models
("mixture": one RSA run on Σ_g P(g|obs) P(m|g); "per-goal": each goal's own speaker, inverted jointly). This
is object accuracy only: no planner, no step limit (the agent and its decision are the lead's).

    python3 benchmarks/language_with_plan_recognition.py [--data DIR] [--limit N] [--every K]
"""
from __future__ import annotations

import argparse
import collections
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.inference import infer_goals  # noqa: E402
from symbolic_fiser.language import WorldFeatures, listen, mixture_from_posterior, parse_sentence  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default=str(ROOT.parent / "shared" / "data" / "hmt-v2-dev"))
    ap.add_argument("--limit", type=int, default=0)
    ap.add_argument("--every", type=int, default=1, help="take every k-th episode")
    ap.add_argument("--min-prob", type=float, default=1e-6, help="goals below this posterior are left out")
    args = ap.parse_args(argv)
    files = sorted(Path(args.data).glob("*.json"))[::args.every]
    if args.limit:
        files = files[:args.limit]
    if not files:
        print(f"no episodes in {args.data}", file=sys.stderr)
        return 2
    hits = collections.defaultdict(lambda: collections.defaultdict(list))
    times = collections.defaultdict(list)
    modes = collections.Counter()
    for f in files:
        ep = load_episode(f)
        obs, truth = ep.observation, ep.truth
        t0 = time.process_time()
        post = infer_goals(obs)
        mixture = mixture_from_posterior(post, min_prob=args.min_prob)
        times["plan recognition"].append(time.process_time() - t0)
        u = parse_sentence(obs.sentence, obs.world)
        fx = WorldFeatures(obs.world)
        meant = set(truth.meant)
        for speakers in ("mixture", "per-goal"):
            t0 = time.process_time()
            res = listen(u, obs.world, mixture, features=fx, speakers=speakers)
            times[f"listen {speakers}"].append(time.process_time() - t0)
            modes[(speakers, res.mode)] += 1
            for which in ("prior", "literal", "pragmatic"):
                if speakers == "per-goal" and which != "pragmatic":
                    continue
                top = res.top(which)
                hits[truth.level][f"{which}/{speakers}"].append(
                    sum(o in meant for o in top) / len(top) if top else 0.0)
    n = len(files)
    cols = ["prior/mixture", "literal/mixture", "pragmatic/mixture", "pragmatic/per-goal"]
    print(f"{n} episodes; object accuracy (top object in A(m); expectation over tied top objects):")
    print(f"  {'level':>5} {'n':>4} " + " ".join(f"{c:>19}" for c in cols))
    for level in sorted(hits):
        h = hits[level]
        print(f"  {level:>5} {len(h[cols[0]]):>4} " +
              " ".join(f"{100 * sum(h[c]) / len(h[c]):>18.1f}%" for c in cols))
    print("modes:", dict(modes))
    for k, v in times.items():
        ms = sorted(t * 1e3 for t in v)
        print(f"{k}: CPU median {statistics.median(ms):.1f} ms, p90 {ms[int(0.9 * (len(ms) - 1))]:.1f} ms, "
              f"max {ms[-1]:.1f} ms")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
