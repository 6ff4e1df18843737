"""`symbolic-fiser run EPISODE [--agent NAME] [--json]`: one episode, the robot's actions."""
from __future__ import annotations

import json
import sys

from ..agents.registry import DEFAULT_AGENT
from ..agents.fiser import GOAL_SPACE  # noqa: E402  (the command line's default goal space)


def register(subparsers) -> None:
    p = subparsers.add_parser("run", help="run an agent on one episode and print its actions")
    p.add_argument("episode", metavar="EPISODE", help="an episode JSON file")
    p.add_argument("--agent", default=DEFAULT_AGENT,
                   help=f"agent name (default: {DEFAULT_AGENT}; see `symbolic-fiser agents`)")
    p.add_argument("--goal-space", choices=("full", "v2"), default=GOAL_SPACE, help="the goal templates the agent recognises plans in: full (the whole benchmark's 69, the default) or v2 (the v2 benchmark's 25 pick-and-place goals)")
    p.add_argument("--json", action="store_true", help="print the decision (actions, target, info) and outcome as JSON")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..agents import registry
    from ..episode import EpisodeError, load_episode
    from ..evaluation.loop import decide, simulate

    try:
        agent = registry.get(args.agent, goal_space=args.goal_space)
        episode = load_episode(args.episode)
    except (KeyError, EpisodeError) as e:
        print(f"error: {e.args[0] if isinstance(e, KeyError) else e}", file=sys.stderr)
        return 2
    decision = decide(agent, episode)
    if args.json:
        outcome = simulate(episode, list(decision.actions))
        out = {"episode": episode.id, "agent": agent.name, **decision.to_dict(),
               "outcome": {"success_step": outcome.success_step, "success_at_demo": outcome.success_at_demo,
                           "success_at_40": outcome.success_at_40, "wasted_steps": outcome.wasted_steps,
                           "handed": outcome.handed}}
        print(json.dumps(out, indent=2))
    else:
        for a in decision.actions:
            print(a)
    return 0
