"""Speed of the game (symbolic_fiser.game.GameEnv) against the issue's targets: a reset within 5x `json.loads` of
the same file, a step under 1 ms. (The benchmark's own environment: about 0.5 s a reset, 25 ms a step; spec
section 9.)

    python benchmarks/bench_game.py [DEV_DIR] [--n 200] [--repeat 3] [--steps 40]

On the first --n episodes (sorted names), each pass times, per episode and view:
- `json.loads` of the file's bytes read from disk (the reference);
- a cold reset: ``GameEnv(path, fully).reset()`` (reading and parsing the file, the episode tables, the first look);
- a warm reset: ``env.reset()`` again on the same env;
- steps: two games per view: the expert's actions; random actions of the valid list (seeded) to the step limit.
Figures are CPU time (process_time, not inflated by other jobs on a shared machine), the fastest of --repeat
passes; both views together.
"""
from __future__ import annotations

import argparse
import json
import random
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from symbolic_fiser.game import GameEnv  # noqa: E402


def one_pass(files, steps: int, seed: int):
    rng = random.Random(seed)
    t_json = t_cold = t_warm = t_step = 0.0
    n_steps = n_resets = 0
    clock = time.process_time
    for f in files:
        for fully in (True, False):
            t = clock()
            with open(f, "rb") as fh:
                raw = json.loads(fh.read())
            t_json += clock() - t
            t = clock()
            env = GameEnv(f, fully=fully, step_limit=steps)
            _, info = env.reset()
            t_cold += clock() - t
            t = clock()
            _, info = env.reset()
            t_warm += clock() - t
            n_resets += 1
            for a in raw["demo_actions"]:  # the expert's game
                t = clock()
                env.step(a)
                t_step += clock() - t
                n_steps += 1
            _, info = env.reset()
            done = False
            while not done:  # random valid actions to the step limit (or a goal, or "stop")
                action = rng.choice(info["valid"])
                t = clock()
                _, _, done, info = env.step(action)
                t_step += clock() - t
                n_steps += 1
    return t_json / n_resets, t_cold / n_resets, t_warm / n_resets, t_step / n_steps, n_steps


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folder", nargs="?", default=str(ROOT.parent / "shared" / "data" / "hmt-v2-dev"))
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    files = sorted(Path(args.folder).glob("*.json"))[:args.n]
    if not files:
        print(f"no episodes in {args.folder}", file=sys.stderr)
        return 2
    for f in files:  # warm the page cache
        f.read_bytes()
    best = min((one_pass(files, args.steps, args.seed) for _ in range(args.repeat)), key=lambda r: r[1] + r[3])
    j, cold, warm, step, n = best
    print(f"{len(files)} episodes x 2 views, {n} steps, best of {args.repeat} (CPU time)")
    print(f"json.loads {j * 1e3:.2f} ms | reset cold (GameEnv(path).reset()) {cold * 1e3:.2f} ms = "
          f"{cold / j:.2f}x json.loads (target <= 5x) | reset warm {warm * 1e3:.3f} ms = {warm / j:.2f}x")
    print(f"step {step * 1e3:.3f} ms (target < 1 ms); benchmark's environment: reset ~500 ms, step ~25 ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
