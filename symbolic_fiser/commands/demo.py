"""`symbolic-fiser demo`: run the default agent on the small episodes that ship with the package."""
from __future__ import annotations

import json
import sys


def register(subparsers) -> None:
    from ..demo import DEFAULT_AGENT
    p = subparsers.add_parser("demo", help="run an agent on the embedded demo episodes and show what it does")
    p.add_argument("episodes", nargs="*", metavar="EPISODE",
                   help="episode files to use instead of the embedded ones")
    p.add_argument("--agent", default=DEFAULT_AGENT, help=f"agent name (default: {DEFAULT_AGENT})")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..actions.human import replay
    from ..agents import registry
    from ..demo import embedded_episodes
    from ..episode import EpisodeError, load_episode
    from ..evaluation.loop import decide, simulate

    try:
        agent = registry.get(args.agent)
    except KeyError as e:
        print(f"error: {e.args[0]}", file=sys.stderr)
        return 2
    paths = args.episodes or embedded_episodes()
    if not paths:
        print("error: no embedded demo episodes (run `python3 -m symbolic_fiser.demo.build`)", file=sys.stderr)
        return 2
    tag = " (privileged: it reads the episode's ground truth)" if agent.privileged else ""
    print(f"agent: {agent.name}{tag}\n")
    solved = 0
    for path in paths:
        try:
            ep = load_episode(path)
        except EpisodeError as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
        obs = ep.observation
        print(f"== {ep.id}")
        print(f"saw: {len(obs.world)} objects; the human did {len(obs.actions)} actions:")
        for a, w in zip(obs.actions, replay(obs.initial_world, obs.actions)):
            print(f"    {a.text(w)}")
        print(f'    and said: "{obs.sentence}"')
        decision = decide(agent, ep)
        target = obs.world.display_name(decision.target) if decision.target else "nothing"
        print(f"chose: {target} ({decision.target})")
        if decision.info:
            info = json.dumps(decision.info)
            print(f"    why: {info if len(info) <= 200 else info[:197] + '...'}")
        outcome = simulate(ep, list(decision.actions))
        print("did:")
        for i, step in enumerate(outcome.rollout.steps, 1):
            mark = "" if step.applied else "   [no effect]"
            print(f"    {i}. {step.text:<40} {step.message}{mark}")
        ok = outcome.success_at_demo
        solved += ok
        limit = outcome.demo_length
        verdict = (f"success in {outcome.success_step} steps (limit {limit})" if ok else
                   f"FAILED (the human holds {', '.join(outcome.handed) or 'nothing'}; limit {limit} steps)")
        print(f"result: {verdict}\n")
    print(f"{solved}/{len(paths)} episodes solved within the expert's demo length")
    return 0
