"""Seconds per episode for a game agent playing the whole game (every decision, the reader, the env's steps), on
one core. Target (issue #19): a partially observable episode under 2 s median for the default game agent.

CPU time (process_time) is printed beside wall time, since the machine is shared. Episodes are taken evenly
across the sorted folder (`--n`), so a short run still spans every goal.

    python3 benchmarks/bench_game_agent.py [PATH] [--agent fiser-ask] [--partial] [--n 60] [--steps 40]
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from symbolic_fiser.agents.registry import DEFAULT_GAME_AGENT, get  # noqa: E402
from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.evaluation.game import player_for  # noqa: E402
from symbolic_fiser.game import GameEnv, play  # noqa: E402

TARGET_S = 2.0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("path", nargs="?", default=str(ROOT.parent / "shared" / "data" / "hmt-v2-dev"))
    ap.add_argument("--agent", default=DEFAULT_GAME_AGENT)
    ap.add_argument("--partial", action="store_true")
    ap.add_argument("--n", type=int, default=60, help="episodes, spread evenly over the folder")
    ap.add_argument("--steps", type=int, default=40)
    args = ap.parse_args(argv)
    files = sorted(Path(args.path).glob("*.json"))
    if not files:
        print(f"no episodes under {args.path}", file=sys.stderr)
        return 2
    files = files[:: max(1, len(files) // args.n)][: args.n]
    wall, cpu, won = [], [], 0
    for f in files:
        player = player_for(get(args.agent), load_episode(f), args.steps)  # as `eval --game` runs it
        env = GameEnv(f, fully=not args.partial, step_limit=args.steps)
        w0, c0 = time.perf_counter(), time.process_time()
        dialogue = play(player, env)
        wall.append(time.perf_counter() - w0)
        cpu.append(time.process_time() - c0)
        won += dialogue.success

    def q(xs, p):
        return sorted(xs)[min(len(xs) - 1, int(p * len(xs)))]

    view = "partially" if args.partial else "fully"
    print(f"agent {args.agent}, {view} observable, {len(files)} episodes from {args.path} ({won} reached the goal)")
    print(f"wall s/episode: median {statistics.median(wall):.2f}, p95 {q(wall, 0.95):.2f}, max {max(wall):.2f}")
    print(f"cpu  s/episode: median {statistics.median(cpu):.2f}, p95 {q(cpu, 0.95):.2f}, max {max(cpu):.2f}"
          f"  (target: median < {TARGET_S:g} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
