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


def _why(info: dict, world) -> list[str]:
    """A few readable lines of what the agent weighed (its posterior and listener, when it has them)."""
    lines = []
    plan = info.get("plan")
    if plan:
        lines.append("goals it inferred from the actions (top 3):")
        for g in plan.get("top_goals", [])[:3]:
            lines.append(f"    {g.get('p', 0):.3f}  {g.get('key', '')}  ({g.get('name', '')})")
    listener = info.get("listener")
    if listener:
        lines.append(f"listener ({listener.get('mode')}): candidates  prior / literal / pragmatic")
        for row in listener.get("table", [])[:4]:
            lines.append(f"    {row['object']:<16} {row['prior']:.3f} / {row['literal']:.3f} / {row['pragmatic']:.3f}")
    if not lines and info:
        text = json.dumps(info)
        lines.append(f"why: {text if len(text) <= 200 else text[:197] + '...'}")
    return lines


def run(args) -> int:
    from ..actions.human import replay
    from ..agents import registry
    from ..demo import demo_episodes
    from ..episode import EpisodeError, load_episode
    from ..evaluation.loop import decide, simulate
    from ..game.texts import clean

    try:
        agent = registry.get(args.agent)
    except KeyError as e:
        print(f"error: {e.args[0]}", file=sys.stderr)
        return 2
    paths = args.episodes or demo_episodes()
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
        for line in _why(decision.info or {}, obs.world):
            print(f"    {line}")
        outcome = simulate(ep, list(decision.actions))
        print("did:")
        for i, step in enumerate(outcome.rollout.steps, 1):
            mark = "" if step.applied else "   [no effect]"
            print(f"    {i}. {step.action:<40} {clean(step.text)}{mark}")
        ok = outcome.success_at_demo
        solved += ok
        limit = outcome.demo_length
        verdict = (f"success in {outcome.success_step} steps (limit {limit})" if ok else
                   f"FAILED (the human holds {', '.join(outcome.handed) or 'nothing'}; limit {limit} steps)")
        print(f"result: {verdict}\n")
    print(f"{solved}/{len(paths)} episodes solved within the expert's demo length")
    return 0
