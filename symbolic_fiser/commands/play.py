"""`symbolic-fiser play EPISODE [--partial] [--agent NAME]`: one episode played as the benchmark's game, step by
step (action, result text, reward, running score; why, where the agent says), then the result line."""
from __future__ import annotations

import json
import sys
import textwrap
from ..agents.fiser import GOAL_SPACE  # noqa: E402  (the command line's default goal space)


def register(subparsers) -> None:
    p = subparsers.add_parser("play", help="play one episode as the benchmark's game and print the dialogue",
                              description="Play one episode file as the benchmark's text game (the robot reads "
                                          "only the game's texts) and print it step by step.")
    p.add_argument("episode", metavar="EPISODE", help="an episode JSON file")
    p.add_argument("--agent", default=None, help="agent name (default: the game's default agent)")
    p.add_argument("--partial", action="store_true", help="the partially observable game")
    p.add_argument("--steps", type=int, default=40, metavar="N", help="the step limit (default 40)")
    p.add_argument("--opening", action="store_true", help="print the whole opening text (with the look)")
    p.add_argument("--goal-space", choices=("full", "v2"), default=GOAL_SPACE, help="the goal templates the agent recognises plans in: full (the whole benchmark's 69, the default) or v2 (the v2 benchmark's 25 pick-and-place goals)")
    p.add_argument("--json", metavar="dialogue.json", help="also write the dialogue as JSON")
    p.set_defaults(func=run)


def _task_lines(opening: str) -> list[str]:
    """The opening's task part (the human's actions and sentence), one sentence a line."""
    start = opening.find("The human agent has taken")
    if start < 0:
        start = opening.find("You cannot see whether")
    end = opening.find("Now you are standing")
    if start < 0 or end < 0:
        return [opening]
    task = opening[start:end].strip()
    head, sep, rest = task.partition("which includes: ")
    lines = [head + sep.strip()] if sep else []
    said = rest.find("Human stops and says") if sep else task.find("Human stops and says")
    body = rest if sep else task
    if said >= 0:
        acts, sentence = body[:said].strip(), body[said:].strip()
    else:
        acts, sentence = body, ""
    lines += ["  " + a.strip() + ("" if a.strip().endswith(".") else ".") for a in acts.split(". ") if a.strip()]
    if sentence:
        lines.append(sentence)
    return lines


#: keys of a Move's why that `play` does not print (timings differ from run to run; the JSON keeps them)
_NOT_SHOWN = ("ms",)


def _meaning_text(m: dict) -> str:
    return "{" + ", ".join(f"{k}={v}" for k, v in m.items()) + "}"


def _option_text(o: dict) -> str:
    """A search option of `fiser-explore`: what it would do, its chance and its cost in steps."""
    return f"{o.get('kind')} {o.get('what')} (p {o.get('p', 0):.3g}, {o.get('cost')} steps)"


def _belief_text(b) -> str:
    """The belief a Move reports: the top meanings (`fiser-ask`), or the scene belief's digest (`fiser-explore`)."""
    if isinstance(b, list):
        return "; ".join(f"{r['p']:.3f} {_meaning_text(r['meaning'])}" for r in b[:3])
    if isinstance(b, dict) and "known" in b:
        known = ", ".join(f"{r['object']} {r['p']:.3g}" for r in b.get("known", [])[:3]) or "none"
        where = ", ".join(f"{r['location']} {r['p']:.3g}" for r in b.get("unseen_at", [])[:3]) or "none"
        return (f"{b.get('worlds')} worlds; P(meant) of known things: {known}; "
                f"P(an unseen meant thing is at): {where}")
    return json.dumps(b, separators=(",", ":"))


def _why_text(why: dict) -> str:
    """A Move's why, short: a one-shot plan as its target and actions; a question's expected score against acting
    now; the belief and search options in words; anything else as key=value pairs."""
    if why.get("one_shot"):
        plan = why.get("plan") or []
        return (f"one-shot plan for {why.get('target')}: " + ", ".join(plan) if plan
                else f"one-shot: no plan ({why.get('target')})")
    parts = []
    why = {k: v for k, v in why.items() if k not in _NOT_SHOWN}
    if "act" in why and isinstance(why.get("questions"), dict):  # a question's expected score against acting now
        qs = sorted(why.pop("questions").items(), key=lambda kv: (-kv[1], kv[0]))
        act = why.pop("act")
        parts.append(f"expected score acting now {act:.3g}")
        if qs:
            parts.append("asking " + "; ".join(f"'{q}' {v:.3g}" for q, v in qs[:3])
                         + (f" (+{len(qs) - 3} more)" if len(qs) > 3 else ""))
    if isinstance(why.get("option"), dict):
        parts.append("chose " + _option_text(why.pop("option")))
        others = why.pop("others", None) or []
        if others:
            parts.append("over " + "; ".join(_option_text(o) for o in others[:2]))
    if "belief" in why:
        parts.append("belief: " + _belief_text(why.pop("belief")))
    for k, v in why.items():
        if isinstance(v, float):
            v = f"{v:.3g}"
        elif not isinstance(v, (str, int)):
            v = json.dumps(v, separators=(",", ":"))
        parts.append(f"{k}={v}")
    return ", ".join(parts)


def run(args) -> int:
    from ..agents import registry
    from ..episode import EpisodeError, load_episode
    from ..evaluation.game import player_for
    from ..game import GameEnv, play
    from ..game.play import reached

    name = args.agent or registry.DEFAULT_GAME_AGENT
    try:
        agent = registry.get(name, goal_space=args.goal_space)
        episode = load_episode(args.episode)
        env = GameEnv(args.episode, fully=not args.partial, step_limit=args.steps)
    except (KeyError, EpisodeError) as e:
        print(f"error: {e.args[0] if e.args else e}", file=sys.stderr)
        return 2
    view = "partially" if args.partial else "fully"
    priv = " [privileged: reads ground truth]" if getattr(agent, "privileged", False) else ""
    print(f"{episode.id}: the game, {view} observable, step limit {args.steps}; agent {name}{priv}")
    player = player_for(agent, episode, args.steps)
    out = sys.stdout

    def show(turn, score):
        n = len(shown) + 1
        shown.append(turn)
        ob = textwrap.shorten(turn.ob, 160, placeholder=" ...")
        out.write(f"{n:3d}  {turn.action:<34} {ob}\n")
        out.write(f"     reward {turn.reward:+g}, score {score:g}\n")
        if turn.why:
            out.write(textwrap.fill("why: " + _why_text(turn.why), 116, initial_indent="     ",
                                    subsequent_indent="          ") + "\n")

    shown: list = []

    class _Opening:
        """Prints the opening as play starts (play gives the texts to the agent; this only shows them)."""

        def __init__(self, inner):
            self.inner = inner

        def reset(self):
            ob, info = self.inner.reset()
            if args.opening:
                print(ob)
            else:
                print("\n".join(_task_lines(ob)))
            print()
            return ob, info

        def step(self, action):
            return self.inner.step(action)

        def __getattr__(self, k):
            return getattr(self.inner, k)

    try:
        dialogue = play(player, _Opening(env), callback=show, episode=episode.id)
    except Exception as e:
        print(f"error: agent {name}: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    ho = dialogue.first_handover
    handover = ("first hand-over right" if ho else "first hand-over wrong" if ho is False else "nothing handed over")
    steps_to_goal = next((i + 1 for i, t in enumerate(dialogue.turns) if reached(t)), None)
    result = (f"success (the goal at step {steps_to_goal})" if dialogue.success else "failure")
    print(f"result: {result}; score {dialogue.score:g}, {dialogue.moves} steps, {dialogue.questions} "
          f"question(s), {handover}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(dialogue.to_dict(), fh, indent=2)
            fh.write("\n")
    return 0
