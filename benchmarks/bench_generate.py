#!/usr/bin/env python3
"""Seconds per generated episode on one core (the issue asks < 0.5 s, aims at 0.2 s).

Usage: python3 benchmarks/bench_generate.py [N] [SEED] [--kinds KINDS] [--goals IDS]
(default 100 episodes, seed 1, bring_me on the v2 goals; one process). Indices without episode (a goal whose tries
all fail) are counted apart.
"""
import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from symbolic_fiser.generation.kinds import load_tasks, parse_goals, parse_kinds  # noqa: E402
from symbolic_fiser.generation.pipeline import Generator, NoEpisode, generate_episode  # noqa: E402
from symbolic_fiser.generation.goals import goal_ids  # noqa: E402
from symbolic_fiser.logic import load_domain  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("n", nargs="?", type=int, default=100)
    ap.add_argument("seed", nargs="?", type=int, default=1)
    ap.add_argument("--kinds", default=None)
    ap.add_argument("--goals", default=None)
    args = ap.parse_args()
    n, seed = args.n, args.seed
    domain = ROOT / "domains" / "handmethat"
    tasks = load_tasks(domain)
    goals = parse_goals(args.goals, goal_ids(load_domain(domain).goal_space("full")), tasks)
    gen = Generator.load(domain, goals, kinds=parse_kinds(args.kinds))
    try:
        generate_episode(gen, seed, 10 ** 6)  # warm caches (domain, grammar)
    except NoEpisode:
        pass
    times, none = [], 0
    for i in range(n):
        t = time.perf_counter()
        try:
            generate_episode(gen, seed, i)
        except NoEpisode:
            none += 1
            continue
        times.append(time.perf_counter() - t)
    times.sort()
    m = len(times)
    mean = sum(times) / max(m, 1)
    print(f"generate: {m} episodes, {mean:.3f} s per episode (mean), median {times[m // 2]:.3f} s, "
          f"p95 {times[int(0.95 * (m - 1))]:.3f} s, max {times[-1]:.3f} s (one process)"
          + (f"; {none} indices without episode" if none else ""))


if __name__ == "__main__":
    main()
