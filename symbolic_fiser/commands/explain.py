"""`symbolic-fiser explain EPISODE [--json] [--plot out.png]`: what plan recognition made of the human's actions.

The report is a list of sections, each a function ``(context) -> dict`` with a "title", "lines" (text) and
"data" (JSON). Other parts add their own (the listener's table) by appending to `SECTIONS` or calling
`add_section`; `explain` renders them in order, as text or as one JSON object keyed by section name.
"""
from __future__ import annotations

import json
import sys
from dataclasses import dataclass, field
from typing import Callable

import numpy as np


@dataclass
class Context:
    episode: object
    posterior: object
    extra: dict = field(default_factory=dict)  # for sections added by other parts


Section = Callable[[Context], dict]
#: The agent whose decision the task-recognition sections show when none is named (`--agent`).
from ..agents.registry import DEFAULT_AGENT  # noqa: E402
from ..agents.fiser import GOAL_SPACE  # noqa: E402  (the command line's default goal space)
SECTIONS: list[tuple[str, Section]] = []


def add_section(name: str, fn: Section) -> None:
    SECTIONS.append((name, fn))


def _fmt(p: float) -> str:
    return f"{p:6.3f}"


def steps_section(ctx: Context) -> dict:
    post = ctx.posterior
    goals = post.goals
    lines, rows = [], []
    final_top = int(np.argmax(post.probs)) if len(goals) else None
    prev = post.history[0]
    moves = []
    for step in post.history[1:]:
        p_new, p_old = np.exp(step.log_probs), np.exp(prev.log_probs)
        with np.errstate(divide="ignore", invalid="ignore"):
            kl = float(np.sum(np.where(p_new > 0, p_new * (step.log_probs - prev.log_probs), 0.0)))
        delta = float(step.log_probs[final_top] - prev.log_probs[final_top]) if final_top is not None else 0.0
        moves.append(kl)
        before, after = prev.top(goals, 3), step.top(goals, 3)
        rows.append({"index": step.index, "action": step.action, "kl": kl, "dlogp_final_top": delta,
                     "top_before": [{"key": k, "p": p} for k, p in before],
                     "top_after": [{"key": k, "p": p} for k, p in after]})
        lines.append(f"{step.index + 1:>2}. {step.action:<45} KL {kl:6.2f}  Δlog p(final top) {delta:+7.2f}")
        for k, p in after:
            lines.append(f"      {_fmt(p)}  {k}")
        prev = step
    most = int(np.argmax(moves)) if moves else None
    if most is not None:
        lines.append(f"The belief moved most at action {most + 1}: {rows[most]['action']} (KL {moves[most]:.2f}).")
    return {"title": "Human actions and the belief after each", "lines": lines,
            "data": {"steps": rows, "most_informative": most}}


def goals_section(ctx: Context) -> dict:
    post = ctx.posterior
    lines, rows = [], []
    for g, p in post.top(5):
        subs = [{"qsvo": list(s.qsvo), "target": s.target} for s in g.subgoals]
        rows.append({"key": g.key, "name": getattr(g, "name", ""), "p": p, "subgoals": subs})
        lines.append(f"{_fmt(p)}  {g.key}  ({getattr(g, 'name', '')})")
        for s, w in post.subgoal_weights(g):
            lines.append(f"          remaining {'⟨' + ', '.join(s.qsvo) + '⟩':<45} {w:5.2f}")
    q = list(post.qsvo().items())[:5]
    lines.append("Remaining sub-goal (QSVO):")
    for s, p in q:
        lines.append(f"{_fmt(p)}  ⟨{', '.join(s)}⟩")
    return {"title": "Top goals", "lines": lines,
            "data": {"top_goals": rows, "qsvo": [{"qsvo": list(s), "p": p} for s, p in q]}}


def useful_section(ctx: Context) -> dict:
    useful = {x: p for x, p in ctx.posterior.useful_objects().items() if p >= 0.01}
    lines = [f"{_fmt(p)}  {x}" for x, p in list(useful.items())[:15]]
    if len(useful) > 15:
        lines.append(f"... and {len(useful) - 15} more with P >= 0.01")
    return {"title": "Useful objects, P(useful) >= 0.01", "lines": lines, "data": {"useful": useful}}


def orders_section(ctx: Context, k: int = 3, show: int = 6) -> dict:
    """For the top goals whose reward tables depend on the unknown location order: the tables' weights, equal and
    after the human's actions (order evidence), and the objects whose P(useful | goal) that moved."""
    post = ctx.posterior
    lines, rows = [], []
    for g, p in post.top(k):
        equal, heard = post.reward_mixture(g, evidence=False), post.reward_mixture(g, evidence=True)
        if len(equal.components) <= 1:
            continue
        # the same tables in the same order (generator_rewards merges the same drawn orders either way)
        eq_w, ev_w = [w for w, _ in equal.components], [w for w, _ in heard.components]
        before, after = equal.mean_useful(), heard.mean_useful()
        moved = sorted(((x, before.get(x, 0.0), after.get(x, 0.0)) for x in set(before) | set(after)),
                       key=lambda t: (-abs(t[2] - t[1]), t[0]))
        moved = [m for m in moved if abs(m[2] - m[1]) >= 0.01][:show]
        rows.append({"key": g.key, "p": p, "equal_weights": eq_w, "evidence_weights": ev_w,
                     "useful_moved": [{"object": x, "equal": a, "evidence": b} for x, a, b in moved]})
        arrow = " / ".join(f"{w:.2f}" for w in eq_w) + "  →  " + " / ".join(f"{w:.2f}" for w in ev_w)
        lines.append(f"{_fmt(p)}  {g.key}: {len(eq_w)} tables, weights {arrow}")
        for x, a, b in moved:
            lines.append(f"          P(useful) {x:<20} {a:5.2f} → {b:5.2f}")
    if not lines:
        lines.append("No top goal's rewards depend on the location order (or its sampled orders agree).")
    return {"title": "Location-order evidence (reward tables: equal weights → weighted by the human's actions)",
            "lines": lines, "data": {"goals": rows, "order_evidence": bool(post.config.order_evidence)}}


add_section("steps", steps_section)
add_section("goals", goals_section)
add_section("useful", useful_section)
add_section("orders", orders_section)


def build(path, agent: str | None = None, goal_space: str | None = None) -> Context:
    """The report's context: the episode, the plan-recognition posterior (in `goal_space`; None: the domain's
    default space), and (``extra["agent"]``) the agent whose decision the task-recognition sections show."""
    from ..episode import load_episode
    from ..inference import infer_goals
    from ..logic import load_domain

    ep = load_episode(path)
    domain = load_domain() if goal_space is None else load_domain().goal_space(goal_space)
    ctx = Context(ep, infer_goals(ep.observation, domain))
    ctx.extra["goal_space"] = goal_space
    if agent is not None:
        ctx.extra["agent"] = agent
    return ctx


def report(ctx: Context) -> dict:
    return {name: fn(ctx) for name, fn in SECTIONS}


def plot(ctx: Context, out: str, k: int = 5) -> None:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise SystemExit("--plot needs matplotlib: pip install 'symbolic-fiser[plot]' (or pip install matplotlib)")
    post = ctx.posterior
    from ..inference.posterior import ranked_goals
    from .plot_labels import _cut, plot_labels

    order = list(ranked_goals(post.probs, post.goals)[:k])
    probs = np.exp(np.stack([s.log_probs for s in post.history]))

    labels = plot_labels(post, order)
    fig, ax = plt.subplots(figsize=(max(9.0, 0.45 * len(labels.xticks) + 4), 5.5))
    xs = np.arange(len(post.history))
    for i, label in zip(order, labels.legend):
        ax.plot(xs, probs[:, i], marker="o", label=label)
    ax.set_xticks(xs, labels.xticks, rotation=40, ha="right", fontsize=7)
    ax.set_xlabel("human action")
    ax.set_ylabel("P(goal | actions so far)")
    ax.set_ylim(0, 1.02)
    title = "shared: " + _cut(labels.shared, 90) if labels.shared else None
    ax.legend(fontsize=7, loc="upper left", title=title, title_fontsize=7)
    ax.set_title(ctx.episode.id)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def run(args) -> int:
    from ..agents.registry import names
    from ..episode import EpisodeError

    if args.agent not in names():
        print(f"error: unknown agent {args.agent!r}; known agents: {', '.join(names())}", file=sys.stderr)
        return 2
    try:
        ctx = build(args.episode, args.agent, args.goal_space)
    except EpisodeError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    rep = report(ctx)
    if args.json:
        print(json.dumps({name: sec["data"] for name, sec in rep.items()}, indent=1))
    else:
        obs = ctx.episode.observation
        print(f"{ctx.episode.id}: {len(obs.actions)} human actions, {len(ctx.posterior.goals)} grounded goals; "
              f"sentence: {obs.sentence!r}")
        for sec in rep.values():
            print(f"\n== {sec['title']}")
            for line in sec["lines"]:
                print(line)
    if args.plot:
        plot(ctx, args.plot)
        print(f"plot written to {args.plot}", file=sys.stderr)
    return 0


def register(subparsers) -> None:
    p = subparsers.add_parser("explain", help="step-by-step plan recognition for one episode")
    p.add_argument("episode", help="an episode JSON file")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.add_argument("--agent", default=DEFAULT_AGENT,
                   help="whose decision the listener / sentence / decision sections show (default fiser; a "
                        "privileged agent such as goal-oracle is given the episode's truth, as in eval)")
    p.add_argument("--goal-space", choices=("full", "v2"), default=GOAL_SPACE, help="the goal templates the agent recognises plans in: full (the whole benchmark's 69, the default) or v2 (the v2 benchmark's 25 pick-and-place goals)")
    p.add_argument("--plot", metavar="OUT.png", help="draw the top goals' posterior over the steps (matplotlib)")
    p.set_defaults(func=run)
