"""The labels of `explain --plot`: each human action on the x axis, and for each goal drawn the part of it that
tells it apart from the others drawn.

A grounded goal's key is its template and its sub-goals joined by " & " (``37: exists alarm inside backpack#1 &
exists pen inside backpack#1``). Goals of one template often share all but one sub-goal, so a key cut to a fixed
width gives several goals the same label. Here a goal is labelled by its template and the sub-goals it does not
share with every other goal drawn; what all of them share is said once, in the legend's title.
"""
from __future__ import annotations

from dataclasses import dataclass

#: The widest label drawn (characters); a longer one ends in "…".
WIDTH = 80


@dataclass(frozen=True)
class PlotLabels:
    xticks: list[str]  # "prior", then each human action in order
    legend: list[str]  # one per goal drawn, in the order given
    shared: str  # the sub-goals every goal drawn has ("" if none)


def _cut(text: str, width: int = WIDTH) -> str:
    return text if len(text) <= width else text[: width - 1] + "…"


def _parts(key: str) -> tuple[str, list[str]]:
    head, sep, body = key.partition(": ")
    if not sep:
        return "", [key]
    return head, [s.strip() for s in body.split(" & ") if s.strip()]


def goal_labels(keys: list[str], width: int = WIDTH) -> tuple[list[str], str]:
    """(a label per goal key, the sub-goals all keys share). Labels are unique whenever the keys are."""
    parts = [_parts(k) for k in keys]
    shared = set(parts[0][1]) if len(parts) > 1 else set()
    for _, subs in parts[1:]:
        shared &= set(subs)
    labels = []
    for head, subs in parts:
        own = [s for s in subs if s not in shared]
        body = " & ".join(own) if own else "(only the shared sub-goals)"
        labels.append(_cut(f"{head}: {body}" if head else body, width))
    # A cut can still merge two labels: number the repeats so that no two goals drawn read the same.
    seen: dict[str, int] = {}
    for i, lab in enumerate(labels):
        n = seen.get(lab, 0)
        seen[lab] = n + 1
        if n:
            labels[i] = _cut(lab, width - 5) + f" [{n + 1}]"
    shared_text = " & ".join(s for s in parts[0][1] if s in shared) if shared else ""
    return labels, shared_text


def plot_labels(posterior, order) -> PlotLabels:
    """The labels for drawing `posterior`'s goals `order` (indices) over its history."""
    xticks = ["prior"] + [f"{s.index + 1}. {s.action}" for s in posterior.history[1:]]
    legend, shared = goal_labels([posterior.goals[i].key for i in order])
    return PlotLabels(xticks, legend, shared)
