"""ms per episode of plan recognition over the whole benchmark's goal space (69 templates) and of the whole
`fiser` decision on it, on one core: CPU time of this process (`time.process_time`, what other jobs on a shared
machine do not inflate) and wall clock, median / p95 / max.

    python3 benchmarks/bench_full_space.py [../shared/data/hmt-full-dev] [--space full] [--limit N] [--stages]

Columns: `decision` = `FiserAgent(domain=<space>).act(observation)` (grounding, plan recognition, listener,
choice: everything the agent does for an episode); with --stages also `tables` (the part of `decision` spent in
the listener's generator reward tables, `inference.pair_rewards.table_mixture`, timed from inside the decision),
`ground` (`logic.ground_all_lazy`, the grounding `infer_goals` does: goals as arrays, made when looked at;
`--eager` times `logic.ground_all`), `infer` (`infer_goals` on those goals) and `digest` (`plan_digest`, the QSVO
and useful objects), the last three run again apart. Target (issue #24): decision ≤ 40 ms median on
hmt-full-dev. Reads no truth.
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

from symbolic_fiser import logic  # noqa: E402
from symbolic_fiser.agents.fiser import FiserAgent  # noqa: E402
from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.evaluation.plan_metrics import plan_digest  # noqa: E402
from symbolic_fiser.inference import infer_goals  # noqa: E402


def _timed(fn, *args, **kw):
    t0, c0 = time.perf_counter(), time.process_time()
    out = fn(*args, **kw)
    return out, 1000 * (time.process_time() - c0), 1000 * (time.perf_counter() - t0)


def _line(name, xs):
    xs = sorted(xs)
    return (f"median {statistics.median(xs):7.1f}  p95 {xs[int(0.95 * (len(xs) - 1))]:7.1f}  "
            f"max {xs[-1]:7.1f}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("path", nargs="?", default=str(ROOT.parent / "shared" / "data" / "hmt-full-dev"))
    ap.add_argument("--space", default="full")
    ap.add_argument("--limit", type=int)
    ap.add_argument("--stages", action="store_true", help="also time grounding, infer_goals and the digest apart")
    ap.add_argument("--eager", action="store_true", help="--stages: time the eager grounding (logic.ground_all)")
    args = ap.parse_args(argv)
    files = sorted(Path(args.path).glob("*.json"))[: args.limit]
    domain = logic.load_domain().goal_space(args.space)
    agent = FiserAgent(domain=domain)
    episodes = [load_episode(f) for f in files]
    agent.act(episodes[0].observation)  # warm: template compilation, data files, caches of the domain
    gc.collect()
    gc.freeze()  # the loaded episodes stay out of the collector's walks (an agent holds one episode at a time)
    cols: dict[str, tuple[list, list]] = {}

    def add(name, cpu, wall):
        c, w = cols.setdefault(name, ([], []))
        c.append(cpu)
        w.append(wall)

    sizes = []
    in_tables = [0.0, 0.0]
    if args.stages:  # time the tables from inside the decision (this process only)
        from symbolic_fiser.agents import fiser as fiser_module
        mixture = fiser_module.table_mixture

        def timed_mixture(*a, **kw):
            out, cpu, wall = _timed(mixture, *a, **kw)
            in_tables[0] += cpu
            in_tables[1] += wall
            return out

        fiser_module.table_mixture = timed_mixture
    for ep in episodes:
        in_tables[:] = [0.0, 0.0]
        _, cpu, wall = _timed(agent.act, ep.observation)
        add("decision", cpu, wall)
        if args.stages:
            add("tables", *in_tables)
            ground = logic.ground_all if args.eager else logic.ground_all_lazy
            goals, cpu, wall = _timed(ground, domain, ep.observation.world)
            add("ground", cpu, wall)
            sizes.append(len(goals))
            post, cpu, wall = _timed(infer_goals, ep.observation, goals=goals)
            add("infer", cpu, wall)
            _, cpu, wall = _timed(plan_digest, post)
            add("digest", cpu, wall)
    print(f"{len(episodes)} episodes, goal space {args.space!r} ({len(domain.templates)} templates)"
          + (f", groundings median {statistics.median(sizes):.0f} max {max(sizes)}" if sizes else ""))
    for name, (cpu, wall) in cols.items():
        print(f"{name:>9} ms  CPU  {_line(name, cpu)}")
        print(f"{'':>9}     wall {_line(name, wall)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
