"""How much weight the reward mixture puts on the table of the run's true location order, with and without
order evidence, on a `generate --fixed-order KEY` run (reads the truth: the goal; the key is the run's own).

    python3 benchmarks/order_evidence_check.py DIR --key KEY [--limit N]

For each episode whose true goal is order-sensitive: the goal-oracle's mixture (`generator_rewards` on the true
goal, equal weights) and the same with `OrderEvidence`; the table the generator's order gives (the same remaining
plan estimate, so only the order differs); prints the mean weight on it and the mean log of it, per level.
"""
from __future__ import annotations

import argparse
import math
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from symbolic_fiser.agents.fiser import GoalHypothesis  # noqa: E402
from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.generation.relaxed import location_order  # noqa: E402
from symbolic_fiser.generation.useful import usefulness  # noqa: E402
from symbolic_fiser.inference.likelihood import Trajectory  # noqa: E402
from symbolic_fiser.inference.order_evidence import OrderEvidence  # noqa: E402
from symbolic_fiser.inference.rewards import generator_rewards, order_sensitive  # noqa: E402
from symbolic_fiser.logic import read_benchmark_goal  # noqa: E402
from symbolic_fiser.planning.cost import CostModel  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("path")
    ap.add_argument("--key", type=int, required=True, help="the run's --fixed-order KEY")
    ap.add_argument("--limit", type=int)
    args = ap.parse_args(argv)
    files = sorted(Path(args.path).glob("*.json"))[: args.limit]
    rows = defaultdict(lambda: defaultdict(list))
    for f in files:
        ep = load_episode(f)
        obs, truth = ep.observation, ep.truth
        subs = tuple(read_benchmark_goal(truth.goal))
        if not order_sensitive(obs.world, subs):
            continue
        traj = Trajectory(obs)
        w0 = traj.states[0]
        rem = CostModel(obs.world).plan_cost(GoalHypothesis(subs))
        true_table = usefulness(obs.world, subs, rem, location_order(w0, subs, key=args.key)).useful_rewards()
        plain = generator_rewards(obs.world, w0, subs, rem)
        weighted = generator_rewards(obs.world, w0, subs, rem, evidence=OrderEvidence(traj, subs))
        for name, mix in (("plain", plain), ("evidence", weighted)):
            p = sum(w for w, r in mix.components if r == true_table)
            for lv in (str(truth.level), "all"):
                rows[lv][name].append(p)
                rows[lv][name + "_log"].append(math.log(max(p, 1e-6)))
                rows[lv][name + "_multi"].append(float(len(mix.components) > 1))
    print(f"{'level':>5} {'n':>5} {'several tables':>15} {'P(true) equal':>14} {'P(true) evidence':>17} "
          f"{'log equal':>10} {'log evidence':>13}")
    for lv in sorted(rows, key=lambda k: (k == "all", k)):
        r = rows[lv]
        m = lambda k: sum(r[k]) / len(r[k])  # noqa: E731
        print(f"{lv:>5} {len(r['plain']):>5} {m('plain_multi'):>15.3f} {m('plain'):>14.3f} {m('evidence'):>17.3f} "
              f"{m('plain_log'):>10.3f} {m('evidence_log'):>13.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
