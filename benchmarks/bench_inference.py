"""ms per episode for plan recognition alone (infer_goals on pre-grounded goals, plus the QSVO and useful-object
digest), on one core. Grounding is timed apart (it belongs to the goal language).

    python3 benchmarks/bench_inference.py [../shared/data/hmt-v2-dev] [--limit N] [--repeat R]

The whole benchmark's goal space (69 templates) and the whole decision on it: benchmarks/bench_full_space.py.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from symbolic_fiser import logic  # noqa: E402
from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.evaluation.plan_metrics import plan_digest  # noqa: E402
from symbolic_fiser.inference import infer_goals  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("path", nargs="?", default=str(ROOT.parent / "shared" / "data" / "hmt-v2-dev"))
    ap.add_argument("--limit", type=int)
    ap.add_argument("--repeat", type=int, default=3, help="best of R runs per episode (the machine is shared)")
    args = ap.parse_args(argv)
    files = sorted(Path(args.path).glob("task-*.json"))[: args.limit]
    domain = logic.load_domain()
    times, ground, sizes = [], [], []
    for f in files:
        ep = load_episode(f)
        t0 = time.perf_counter()
        goals = logic.ground_all(domain, ep.observation.world)
        ground.append(1000 * (time.perf_counter() - t0))
        sizes.append(len(goals))
        best = float("inf")
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            plan_digest(infer_goals(ep.observation, goals=goals))
            best = min(best, 1000 * (time.perf_counter() - t0))
        times.append(best)
    times.sort()
    print(f"{len(files)} episodes, {statistics.median(sizes):.0f} grounded goals median (max {max(sizes)})")
    print(f"plan recognition ms/episode: median {statistics.median(times):.1f}, "
          f"p95 {times[int(0.95 * (len(times) - 1))]:.1f}, max {times[-1]:.1f}")
    print(f"grounding ms/episode (not included): median {statistics.median(ground):.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
