"""A game agent played inside the benchmark's own environment and inside ours, on the same episodes, both views.

    . ../shared/tools/hmt-env/env.sh && PYTHONPATH=$PWD:$PYTHONPATH $PY scripts/benchmark_env_play.py \\
        ../shared/data/hmt-v2-dev [--n 30] [--agent fiser-ask] [--seed 7] [--partial-only]

Needs the benchmark's `HMTJerichoEnv` (built by ../shared/tools/hmt-env/setup.sh; not a dependency of the project).
For each of `--n` episodes drawn with `--seed`, and each view, the agent (the game's default unless `--agent`) plays
through `symbolic_fiser.game.play` once in `HMTJerichoEnv(path, None, fully, step_limit=40)` and once in
`GameEnv(path, fully=..., step_limit=40)`. The robot gets the same texts in both, except that the benchmark's
environment words the human's sentence anew at each reset (a random template of the same utterance). Printed per
view: episodes, how many reached the goal in the benchmark's environment, the mean score there and in ours, how
many episodes score differently and how many play different actions; then each differing episode with both
sentences. Exit status 1 when any score differs.
"""
from __future__ import annotations

import argparse
import contextlib
import io
import random
import re
import sys
from pathlib import Path

SAID = re.compile(r"Human stops and says '(.*?)'(?=\s|$)")


class Quiet:
    """An environment whose own prints are swallowed; keeps the last info (the benchmark's score)."""

    def __init__(self, env):
        self.env, self.info = env, None

    def reset(self):
        with contextlib.redirect_stdout(io.StringIO()):
            ob, self.info = self.env.reset()
        self.opening = ob
        return ob, self.info

    def step(self, action):
        with contextlib.redirect_stdout(io.StringIO()):
            ob, reward, done, self.info = self.env.step(action)
        return ob, reward, done, self.info


def sentence(opening: str) -> str:
    m = SAID.search(opening)
    return m.group(1) if m else "?"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("episodes", type=Path)
    ap.add_argument("--n", type=int, default=30)
    ap.add_argument("--agent", default=None)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--partial-only", action="store_true")
    args = ap.parse_args(argv)
    with contextlib.redirect_stdout(io.StringIO()):
        from data_generation.text_interface.jericho_env import HMTJerichoEnv
    from symbolic_fiser.agents import registry
    from symbolic_fiser.game import GameEnv, play

    name = args.agent or registry.DEFAULT_GAME_AGENT
    files = sorted(str(p) for p in args.episodes.glob("*.json"))
    chosen = random.Random(args.seed).sample(files, min(args.n, len(files)))
    any_diff = False
    for fully in ((False,) if args.partial_only else (True, False)):
        rows, differing = [], []
        for f in chosen:
            ref = Quiet(HMTJerichoEnv(f, None, fully, step_limit=40, get_valid=True))
            ours = Quiet(GameEnv(f, fully=fully, step_limit=40))
            d_ref = play(registry.get(name), ref)
            d_ours = play(registry.get(name), ours)
            s_ref, s_ours = ref.info["score"], ours.info["score"]
            acts_ref = [t.action for t in d_ref.turns]
            acts_ours = [t.action for t in d_ours.turns]
            rows.append((s_ref, s_ours, acts_ref == acts_ours, bool(d_ref.success)))
            if s_ref != s_ours or acts_ref != acts_ours:
                differing.append((Path(f).name, s_ref, s_ours, sentence(ref.opening), sentence(ours.opening)))
        n = len(rows)
        view = "fully" if fully else "partially"
        print(f"{name}, {view} observable, {n} episodes: reached the goal in the benchmark's environment "
              f"{sum(r[3] for r in rows)}/{n}; mean score there {sum(r[0] for r in rows) / n:.2f}, in ours "
              f"{sum(r[1] for r in rows) / n:.2f}; score differs in {sum(r[0] != r[1] for r in rows)}, actions "
              f"differ in {sum(not r[2] for r in rows)}")
        for ep, a, b, said_ref, said_ours in differing:
            print(f"  {ep}: score {a} there, {b} ours; said there '{said_ref}', ours '{said_ours}'")
        any_diff = any_diff or any(r[0] != r[1] for r in rows)
    return 1 if any_diff else 0


if __name__ == "__main__":
    sys.exit(main())
