"""The listener's section of `symbolic-fiser explain`: the sentence as read, and per candidate object the prior,
literal and pragmatic P(object ∈ A(m)).

`explain` renders the sections registered with `explain.add_section`; the CLI imports every module of this
package when it starts, so registering here adds the section to every `explain` run. (No sub-command of its own.)
"""
from __future__ import annotations

from . import explain


def listener_section(ctx) -> dict:
    from ..language import listen_observation, mixture_from_posterior

    res = listen_observation(ctx.episode.observation, mixture_from_posterior(ctx.posterior, min_prob=1e-6))
    ctx.extra["listener"] = res
    lines = [f"sentence: {ctx.episode.observation.sentence!r} → {res.utterance}"]
    if res.sentence_error:
        lines.append(f"UNREADABLE, read as 'that': {res.sentence_error}")
    lines.append(f"mode: {res.mode}; {res.n_meanings} meanings with prior mass, {res.n_utterances} utterances")
    lines.append(f"  {'object':<24} {'prior':>7} {'literal':>8} {'pragmatic':>10}  in A(u)")
    for row in res.table(8):
        lines.append(f"  {row['object']:<24} {row['prior']:7.3f} {row['literal']:8.3f} {row['pragmatic']:10.3f}  "
                     f"{'yes' if row['in_utterance'] else 'no'}")
    if res.meaning_posterior:
        lines.append("most probable meanings (pragmatic):")
        lines += [f"  {p:6.3f}  {m}" for m, p in res.meaning_posterior[:5]]
    return {"title": "Listener: P(object ∈ A(m) | sentence, actions)", "lines": lines, "data": res.to_info(8)}


if "listener" not in {name for name, _ in explain.SECTIONS}:
    explain.add_section("listener", listener_section)
