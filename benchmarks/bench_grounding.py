#!/usr/bin/env python3
"""Grounding speed: the whole grounding of one scene (`ground_all`: v2's 25 templates, or --space full's 69), per episode.

    python3 benchmarks/bench_grounding.py [PATH ...] [--repeat 5] [--limit N] [--space v2|full]

Prints the median / p95 / max milliseconds per scene (best of --repeat runs per scene, so that a scheduler
hiccup on a shared machine does not count as grounding time; wall clock and this process's CPU time), the number of groundings per scene, and the time
of the first (cold) call, which also compiles the templates. Target: 20 ms per scene.
"""
from __future__ import annotations

import argparse
import gc
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.logic import ground_all, load_domain  # noqa: E402


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("paths", nargs="*", default=[str(ROOT.parent / "shared" / "data" / "hmt-v2-dev")])
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--limit", type=int, default=None)
    p.add_argument("--space", default="v2", help="the goal space: v2 (25 templates) or full (69)")
    args = p.parse_args(argv)
    files = []
    for path in map(Path, args.paths):
        files.extend(sorted(path.glob("*.json")) if path.is_dir() else [path])
    files = files[: args.limit] if args.limit else files
    if not files:
        print("no episode files", file=sys.stderr)
        return 1
    t0 = time.perf_counter()
    domain = load_domain(space=args.space)
    t_domain = time.perf_counter() - t0
    worlds = [load_episode(f).observation.world for f in files]
    t0 = time.perf_counter()
    ground_all(domain, worlds[0])
    t_cold = time.perf_counter() - t0
    times, sizes = [], []
    gc.collect()
    # the 668 loaded worlds (~170k objects) would make every full garbage collection triggered by grounding's
    # allocations walk them all; an agent holds one episode at a time, so freeze them out of the collector
    gc.freeze()
    cpu = []
    for w in worlds:
        best = best_cpu = float("inf")
        for _ in range(args.repeat):
            t0, c0 = time.perf_counter(), time.process_time()
            goals = ground_all(domain, w)
            best = min(best, time.perf_counter() - t0)
            best_cpu = min(best_cpu, time.process_time() - c0)
        times.append(best * 1e3)
        cpu.append(best_cpu * 1e3)
        sizes.append(len(goals))
    slowest = max(range(len(times)), key=times.__getitem__)
    print(f"slowest scene: {files[slowest].name} ({sizes[slowest]} groundings)")
    times.sort()
    p95 = times[min(len(times) - 1, int(0.95 * len(times)))]
    print(f"scenes: {len(worlds)}  (load_domain {t_domain * 1e3:.1f} ms, first ground_all {t_cold * 1e3:.1f} ms)")
    print(f"ground_all, {len(domain.templates)} templates, ms per scene: median {statistics.median(times):.2f}  p95 {p95:.2f}  "
          f"max {times[-1]:.2f}  (target 20)")
    cpu.sort()
    print(f"  CPU time of this process (less sensitive to other jobs on the machine): median "
          f"{statistics.median(cpu):.2f}  p95 {cpu[min(len(cpu) - 1, int(0.95 * len(cpu)))]:.2f}  max {cpu[-1]:.2f}")
    print(f"groundings per scene: median {statistics.median(sizes):.0f}  max {max(sizes)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
