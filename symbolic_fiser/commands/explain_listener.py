"""The task-recognition sections of `symbolic-fiser explain`, read from the agent's own decision (`--agent`,
default `fiser`), so they show what the agent actually weighed:

* ``listener``: the sentence as read, and per candidate object the prior, literal and pragmatic
  P(object ∈ A(m)) of the agent's listener (its own context: per-goal speakers, reward tables, masks);
* ``sentence``: the goals and the remaining sub-goal (QSVO) once the sentence is heard (the per-goal listener
  updates P(goal) by how likely each goal's speaker was to say it);
* ``decision``: the object handed over, why (the expected-success values of the candidates and their plan
  lengths), and the robot's actions.

`explain` renders the sections registered with `explain.add_section`; the CLI imports every module of this
package when it starts, so registering here adds the sections to every `explain` run. (No sub-command of its own.)
An agent that leaves no such details (e.g. `heuristic`) gets the decision section only.
"""
from __future__ import annotations

from . import explain
from .explain import DEFAULT_AGENT


def decision_of(ctx):
    """The agent's decision on the episode, computed once per report. A privileged agent gets the truth, as in
    `eval` (explain reads the episode file, truth included)."""
    if "decision" not in ctx.extra:
        from ..agents.registry import get

        agent = get(ctx.extra.get("agent", DEFAULT_AGENT), goal_space=ctx.extra.get("goal_space"))
        truth = ctx.episode.truth if getattr(agent, "privileged", False) else None
        ctx.extra["decision"] = agent.act(ctx.episode.observation, truth)
    return ctx.extra["decision"]


def listener_section(ctx) -> dict:
    info = decision_of(ctx).info.get("listener")
    title = f"Listener of {ctx.extra.get('agent', DEFAULT_AGENT)}: P(object ∈ A(m) | sentence, actions)"
    if info is None:
        return {"title": title, "lines": ["(this agent has no listener)"], "data": None}
    lines = [f"sentence: {ctx.episode.observation.sentence!r} → {info['reading']}"]
    if info.get("sentence_error") and info.get("lenient"):
        le = info["lenient"]
        lines.append(f"the grammar could not read it ({info['sentence_error']}); the lenient reader read "
                     f"{le['reading']}")
        for what in ("skipped", "corrected", "lexicon", "dropped"):
            if le.get(what):
                label = {"skipped": "not understood (skipped: the reading widens)",
                         "lexicon": "read through the lexicon"}.get(what, what)
                lines.append(f"  {label}: "
                             f"{', '.join(' → '.join(c) if isinstance(c, list) else c for c in le[what])}")
    elif info.get("sentence_error"):
        lines.append(f"UNREADABLE, read as 'that': {info['sentence_error']}")
    lines.append(f"mode: {info['mode']}; {info['n_meanings']} meanings with prior mass, "
                 f"{info['n_utterances']} utterances; decided by the {info.get('decided_by', 'pragmatic')} column")
    lines.append(f"  {'object':<24} {'prior':>7} {'literal':>8} {'pragmatic':>10}  in A(u)")
    for row in info["table"][:8]:
        lines.append(f"  {row['object']:<24} {row['prior']:7.3f} {row['literal']:8.3f} {row['pragmatic']:10.3f}  "
                     f"{'yes' if row['in_utterance'] else 'no'}")
    if info.get("meanings"):
        lines.append("most probable meanings (pragmatic):")
        lines += [f"  {p:6.3f}  {m}" for m, p in info["meanings"][:5]]
    return {"title": title, "lines": lines, "data": info}


def sentence_section(ctx) -> dict:
    task = decision_of(ctx).info.get("task")
    title = "After the sentence: goals and remaining sub-goal"
    if task is None:
        return {"title": title, "lines": ["(this agent infers no goal)"], "data": None}
    lines = [f"{g['p']:6.3f}  {g['key']}" for g in task["top_goals"]]
    lines.append("Remaining sub-goal (QSVO) given the sentence:")
    lines += [f"{q['p']:6.3f}  ⟨{', '.join(q['qsvo'])}⟩" for q in task["qsvo"]]
    return {"title": title, "lines": lines, "data": task}


def decision_section(ctx) -> dict:
    d = decision_of(ctx)
    why = d.info.get("decision") or {}
    lines = [f"hand over: {d.target}" + (f"  ({why['rule']})" if why.get("rule") else "")]
    rows = why.get("near_ties") or []
    if rows:
        value = "value" if any("value" in r for r in rows) else "score"
        lines.append(f"  {'candidate':<24} {value:>8} {'plan length':>12}")
        for r in rows:
            lines.append(f"  {r['object']:<24} {r.get(value, 0.0):8.3f} {str(r.get('plan_length')):>12}")
    rr = d.info.get("reranker")
    if rr:
        sym = d.info.get("symbolic_decision") or {}
        lines.append(f"reranker: {'overrode' if rr.get('changed') else 'kept'} the symbolic choice "
                     f"{sym.get('target', '?')}: {rr.get('reason', '')}")
        lines.append(f"  {'candidate':<24} {'p':>8} {'symbolic rank':>14}")
        for r in rr.get("table", []):
            lines.append(f"  {r['object']:<24} {r['p']:8.3f} {r['symbolic_rank']:>14}")
    lines.append("robot: " + ("; ".join(d.actions) if d.actions else f"(no plan: {d.info.get('reason', '?')})"))
    return {"title": "Decision", "lines": lines,
            "data": {"target": d.target, "actions": list(d.actions), "why": why, "reranker": rr}}


_present = {name for name, _ in explain.SECTIONS}
for _name, _fn in (("listener", listener_section), ("sentence", sentence_section), ("decision", decision_section)):
    if _name not in _present:
        explain.add_section(_name, _fn)
