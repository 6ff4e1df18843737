"""Checks the generator's tests share: an episode's expert demonstration replayed in the game reaches the goal,
and the `generate` command's files do not depend on the hash seed or the number of jobs."""
import os
import subprocess
import sys

from conftest import ROOT


def assert_demo_reaches_goal(path, demo_actions):
    """The game on episode file `path`, stepped through `demo_actions`, ends with a positive reward."""
    from symbolic_fiser.game import GameEnv
    env = GameEnv(path, step_limit=None)
    env.reset()
    done, r = False, 0
    for a in demo_actions:
        _, r, done, _ = env.step(a)
        if done:
            break
    assert done and r > 0, (path.name, demo_actions)


def generated_across_hash_seeds(tmp_path, args) -> list[dict]:
    """Per run of ``generate domains/handmethat ARGS --out ... --quiet`` (hash seed 1 with one job, hash seed 4242
    with two): the files it wrote, name -> bytes."""
    outs = []
    for hs, jobs in (("1", "1"), ("4242", "2")):
        out = tmp_path / f"h{hs}"
        env = dict(os.environ, PYTHONHASHSEED=hs)
        subprocess.run([sys.executable, "-m", "symbolic_fiser", "generate", "domains/handmethat", *args,
                        "--out", str(out), "--jobs", jobs, "--quiet"], cwd=ROOT, env=env, check=True)
        outs.append({p.name: p.read_bytes() for p in out.glob("*.json")})
    return outs
