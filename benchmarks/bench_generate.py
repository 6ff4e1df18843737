#!/usr/bin/env python3
"""Seconds per generated episode on one core (the issue asks < 0.5 s, aims at 0.2 s).

Usage: python3 benchmarks/bench_generate.py [N] [SEED]   (default 100 episodes, seed 1; one process)
"""
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from symbolic_fiser.generation.pipeline import Generator, generate_episode  # noqa: E402


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 1
    gen = Generator.load(ROOT / "domains" / "handmethat")
    generate_episode(gen, seed, 10 ** 6)  # warm caches (domain, grammar)
    times = []
    for i in range(n):
        t = time.perf_counter()
        generate_episode(gen, seed, i)
        times.append(time.perf_counter() - t)
    times.sort()
    mean = sum(times) / n
    print(f"generate: {n} episodes, {mean:.3f} s per episode (mean), median {times[n // 2]:.3f} s, "
          f"p95 {times[int(0.95 * (n - 1))]:.3f} s, max {times[-1]:.3f} s (one process)")


if __name__ == "__main__":
    main()
