"""The cut-off kernel on generated episodes: how L − (n + remaining plan) falls under the true goal, and what a
kernel fit to it does to plan recognition (reads the truth: a diagnostic for choosing on generated data, never
part of an agent; never run it on ../shared for a choice).

    python3 benchmarks/plan_recognition_kernel.py fit DIR [--every K]          # the empirical kernels
    python3 benchmarks/plan_recognition_kernel.py score DIR --every K --kernels FIT.json [--which trailing]

`fit`: per episode, d = len(_possible_solution) − n − plan_cost(true goal) at the last state, tallied with and
without a trailing walk (an empty-handed walk after the last put or state action), and the kernels on
[−3, 3] (counts + 0.5) as JSON. `score`: mean log P(true goal) and goal top-1 under the shipped kernel and under
the fitted ones (`ModelConfig.cutoff_kernel_trailing`, then both), on one file in K.
"""
from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from symbolic_fiser import logic  # noqa: E402
from symbolic_fiser.agents.fiser import GoalHypothesis  # noqa: E402
from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.inference import infer_goals  # noqa: E402
from symbolic_fiser.inference.likelihood import Trajectory, loglik_matrix_fast  # noqa: E402
from symbolic_fiser.inference.posterior import model_config, template_log_prior  # noqa: E402

SUPPORT = range(-3, 4)


def offsets(path: Path) -> tuple[int, bool]:
    """(L − n − plan_cost(true goal), whether the trajectory ends with a trailing walk) of one episode."""
    raw = json.loads(path.read_text())
    ep = load_episode(path)
    goal = GoalHypothesis(tuple(logic.read_benchmark_goal(ep.truth.goal)))
    post = infer_goals(ep.observation, goals=[goal])
    traj = post.trajectory
    d = len(raw["_possible_solution"]) - len(raw["action_list"]) - int(post.model.plan_cost(goal))
    return d, traj.last_step < traj.n - 1


def kernel(counts: Counter) -> list:
    return [[d, round(counts.get(d, 0) + 0.5, 1)] for d in SUPPORT]


def fit(files) -> dict:
    tally = {True: Counter(), False: Counter()}
    for f in files:
        d, trailing = offsets(f)
        tally[trailing][d] += 1
    return {"trailing": kernel(tally[True]), "no_trailing": kernel(tally[False]),
            "n": {"trailing": sum(tally[True].values()), "no_trailing": sum(tally[False].values())},
            "tally": {str(k): dict(sorted(v.items())) for k, v in tally.items()}}


def score(files, configs: dict, space: str, which: str = "all") -> dict:
    """Mean log P(true goal) and top-1 per config, the goals and the trajectory built once per episode."""
    domain = logic.load_domain().goal_space(space)
    out = {name: {"logp": [], "top1": []} for name in configs}
    for f in files:
        ep = load_episode(f)
        traj = Trajectory(ep.observation)
        trailing = traj.last_step < traj.n - 1
        if (which == "trailing" and not trailing) or (which == "other" and trailing):
            continue
        goals = logic.ground_all_lazy(domain, ep.observation.world)
        truth = frozenset(logic.read_benchmark_goal(ep.truth.goal))
        prior = template_log_prior(goals)
        ti = None
        for name, cfg in configs.items():
            logp = prior + loglik_matrix_fast(goals, traj, model_config(cfg)).sum(axis=0)
            logp = logp - (logp.max() + np.log(np.exp(logp - logp.max()).sum()))
            if ti is None:
                top = [int(i) for i in np.argsort(-logp)[:200]]
                ti = next((i for i in top if frozenset(goals[i].subgoals) == truth), -1)
            if ti < 0:
                break
            out[name]["logp"].append(float(max(logp[ti], -50.0)))
            out[name]["top1"].append(float(logp[ti] >= logp.max() - 1e-9))
    return {name: {"n": len(v["logp"]), "mean_logp": round(float(np.mean(v["logp"])), 4),
                   "top1": round(float(np.mean(v["top1"])), 4)} for name, v in out.items()}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("mode", choices=("fit", "score"))
    ap.add_argument("dir")
    ap.add_argument("--every", type=int, default=1)
    ap.add_argument("--offset", type=int, default=0)
    ap.add_argument("--kernels")
    ap.add_argument("--space", default="full")
    ap.add_argument("--which", choices=("all", "trailing", "other"), default="all",
                    help="score only the episodes with (without) a trailing walk")
    args = ap.parse_args(argv)
    files = sorted(Path(args.dir).glob("*.json"))[args.offset::args.every]
    if args.mode == "fit":
        print(json.dumps(fit(files)))
        return 0
    fitted = json.loads(Path(args.kernels).read_text())
    trail = tuple(tuple(x) for x in fitted["trailing"])
    notrail = tuple(tuple(x) for x in fitted["no_trailing"])
    configs = {"shipped": {}, "trailing kernel": {"cutoff_kernel_trailing": trail},
               "both kernels": {"cutoff_kernel_trailing": trail, "cutoff_kernel": notrail}}
    print(json.dumps(score(files, configs, args.space, args.which), indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
