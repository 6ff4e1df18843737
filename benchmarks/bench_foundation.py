"""Foundation figures on the dev set: ms per episode for load_episode, for load + plan(A(m)), and the wall time
of a whole `eval --agent oracle` run (and plan_lengths over every movable object of a scene).

    python3 benchmarks/bench_foundation.py [DEV_DIR] [--jobs 2] [--repeat 3]

Files are read once before timing (warm page cache); each figure is the best of --repeat passes over the set.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.evaluation import run_eval, summarize  # noqa: E402
from symbolic_fiser.planning.bfs import plan_handover, plan_lengths  # noqa: E402


def per_episode(files, fn) -> list[float]:
    out = []
    for f in files:
        t = time.perf_counter()
        fn(f)
        out.append((time.perf_counter() - t) * 1000)
    return out


def best_pass(files, fn, repeat) -> tuple[float, float, float]:
    """(mean, median, CPU) ms per episode of the fastest pass; CPU time (process_time) is not inflated by other
    jobs on a shared machine the way wall time is."""
    passes = []
    for _ in range(repeat):
        c = time.process_time()
        wall = per_episode(files, fn)
        passes.append((wall, (time.process_time() - c) * 1000 / len(files)))
    best, cpu = min(passes, key=lambda p: sum(p[0]))
    return statistics.fmean(best), statistics.median(best), min(p[1] for p in passes)


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("dev", nargs="?", default=str(ROOT.parent / "shared" / "data" / "hmt-v2-dev"))
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--repeat", type=int, default=3)
    args = p.parse_args()
    files = sorted(Path(args.dev).glob("*.json"))
    if not files:
        print(f"no episodes in {args.dev}", file=sys.stderr)
        return 2
    for f in files:
        f.read_bytes()

    json_mean, json_med, json_cpu = best_pass(files, lambda f: json.loads(f.read_bytes()), args.repeat)
    load_mean, load_med, load_cpu = best_pass(files, load_episode, args.repeat)

    def load_plan(f):
        ep = load_episode(f)
        plan_handover(ep.observation.world, ep.truth.meant)

    lp_mean, lp_med, lp_cpu = best_pass(files, load_plan, args.repeat)
    worlds = [load_episode(f).observation.world for f in files]
    t = time.perf_counter()
    for w in worlds:
        plan_lengths(w, w.movables)
    pl_ms = (time.perf_counter() - t) / len(worlds) * 1000
    t = time.perf_counter()
    summary = summarize(run_eval([args.dev], "oracle", jobs=args.jobs, progress=False), "oracle")
    wall = time.perf_counter() - t

    print(f"episodes: {len(files)}  ({args.dev})")
    print("ms per episode              wall mean  wall median   CPU mean")
    print(f"json.loads alone             {json_mean:9.3f}  {json_med:11.3f}  {json_cpu:9.3f}")
    print(f"load_episode (target 3 ms)   {load_mean:9.3f}  {load_med:11.3f}  {load_cpu:9.3f}")
    print(f"load + plan_handover(A(m))   {lp_mean:9.3f}  {lp_med:11.3f}  {lp_cpu:9.3f}")
    print(f"plan_lengths(every movable object): {pl_ms:.3f} ms/episode (wall mean)")
    print(f"eval --agent oracle --jobs {args.jobs}: {wall:6.2f} s wall for {summary['n']} episodes "
          f"(target 60 s); success_at_demo all = {summary['levels']['all']['success_at_demo']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
