"""ms per episode for a whole agent's decision (plan recognition + listener + decision + plan), on one core.

Loading the episode is not included (see bench_foundation.py). Each episode is decided `--repeat` times and the
best is kept, since the machine is shared; CPU time (process_time) is printed beside wall time for the same reason.

    python3 benchmarks/bench_agent.py [PATH] [--agent fiser] [--limit N] [--repeat R]
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from symbolic_fiser.agents.registry import get  # noqa: E402
from symbolic_fiser.episode import load_episode  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("path", nargs="?", default=str(ROOT.parent / "shared" / "data" / "hmt-v2-dev"))
    ap.add_argument("--agent", default="fiser")
    ap.add_argument("--limit", type=int)
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args(argv)
    files = sorted(Path(args.path).glob("*.json"))[: args.limit]
    if not files:
        print(f"no episodes under {args.path}", file=sys.stderr)
        return 2
    agent = get(args.agent)
    episodes = [load_episode(f) for f in files]
    agent.act(episodes[0].observation, episodes[0].truth if agent.privileged else None)  # warm caches
    wall, cpu = [], []
    for ep in episodes:
        truth = ep.truth if agent.privileged else None
        best_w = best_c = float("inf")
        for _ in range(args.repeat):
            w0, c0 = time.perf_counter(), time.process_time()
            agent.act(ep.observation, truth)
            best_w = min(best_w, time.perf_counter() - w0)
            best_c = min(best_c, time.process_time() - c0)
        wall.append(best_w * 1000)
        cpu.append(best_c * 1000)

    def q(xs, p):
        return sorted(xs)[min(len(xs) - 1, int(p * len(xs)))]

    print(f"agent {args.agent}: {len(files)} episodes from {args.path}")
    print(f"wall ms/episode: median {statistics.median(wall):.1f}, p95 {q(wall, 0.95):.1f}, max {max(wall):.1f}")
    print(f"cpu  ms/episode: median {statistics.median(cpu):.1f}, p95 {q(cpu, 0.95):.1f}, max {max(cpu):.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
