"""Plan-recognition metrics (issue 4), per episode: f(episode, decision, outcome) -> dict[str, float | None].

They read the posterior digest an agent leaves in ``decision.info["plan"]`` (see `plan_digest`) and compare it
with the episode's truth (`_goal`, `_subgoal`, `_useful_objects`); evaluation may read truth, agents never do.

* qsvo_accuracy: the top-1 QSVO of the remaining sub-goal equals the QSVO of `_subgoal`.
* goal_top1 / goal_top5: the true goal (as a set of sub-goals) is the most probable / among the 5 most probable.
* useful_precision / useful_recall: objects with P(useful) >= 0.5 against `_useful_objects` (A(g)).
"""
from __future__ import annotations

from ..logic.subgoal import Subgoal
from ..ranking import at_least

USEFUL_THRESHOLD = 0.5


def subgoal_row(s: Subgoal) -> list:
    """A sub-goal as JSON: its six placement fields, then (only for the whole benchmark's sub-goals, so a v2 row
    is as before) a dict of the fields that differ from their defaults (`subject`, `subject_states`, ...)."""
    row = [s.quantifier, s.subject_type, s.relation, s.target, s.target_type, s.target_closed]
    extra = {k: getattr(s, k) for k in _EXTRA if getattr(s, k) != _DEFAULTS[k]}
    if extra:
        row.append({k: [list(kv) for kv in v] if k.endswith("_states") else v for k, v in extra.items()})
    return row


_EXTRA = ("subject", "subject_states", "target_states", "target_each")
_DEFAULTS = {"subject": None, "subject_states": (), "target_states": (), "target_each": False}


def subgoal_from_row(row: list) -> Subgoal:
    """The inverse of `subgoal_row`."""
    extra = dict(row[6]) if len(row) > 6 else {}
    for k in ("subject_states", "target_states"):
        if k in extra:
            extra[k] = tuple(tuple(kv) for kv in extra[k])
    return Subgoal(*row[:6], **extra)


def plan_digest(posterior, k: int = 5, meant: dict[str, float] | None = None) -> dict:
    """What an agent stores in Decision.info["plan"]: JSON-serialisable, enough for the metrics below.
    `meant` (name → P(meant), e.g. the listener's pragmatic column): the QSVO is then read given the sentence
    (`GoalPosterior.qsvo(meant=...)`), which is what an agent that has heard the sentence should report."""
    # GoalPosterior.summary's fields, each computed once (useful_objects() is the costly one)
    qsvo = posterior.qsvo(meant=meant) if meant is not None else posterior.qsvo()
    return {
        "top_goals": [{"key": g.key, "name": getattr(g, "name", g.key), "p": p,
                       "subgoals": [subgoal_row(s) for s in g.subgoals]} for g, p in posterior.top(k)],
        "qsvo": [{"qsvo": list(q), "p": p} for q, p in list(qsvo.items())[:k]],
        "useful": {x: p for x, p in posterior.useful_objects().items() if at_least(p, 0.01)},
        "qsvo_from": "actions+sentence" if meant is not None else "actions",
    }


def _truth_subgoals(truth):
    from ..logic import read_benchmark_goal, read_benchmark_subgoal
    return frozenset(read_benchmark_goal(truth.goal)), read_benchmark_subgoal(truth.subgoal)


def metrics_from_digest(digest: dict, truth) -> dict[str, float | None]:
    if truth is None or truth.goal is None:
        return {k: None for k in ("qsvo_accuracy", "goal_top1", "goal_top5", "useful_precision", "useful_recall")}
    goal, sub = _truth_subgoals(truth)
    tops = [frozenset(subgoal_from_row(row) for row in g["subgoals"]) for g in digest["top_goals"]]
    qsvo = digest["qsvo"]
    pred_q = tuple(qsvo[0]["qsvo"]) if qsvo else None
    useful = {x for x, p in digest["useful"].items() if at_least(p, USEFUL_THRESHOLD)}
    true_useful = set(truth.useful)
    tp = len(useful & true_useful)
    return {
        "qsvo_accuracy": float(pred_q == sub.qsvo),
        "goal_top1": float(bool(tops) and tops[0] == goal),
        "goal_top5": float(goal in tops[:5]),
        "useful_precision": tp / len(useful) if useful else None,
        "useful_recall": tp / len(true_useful) if true_useful else None,
    }


def _digest(decision):
    info = getattr(decision, "info", None) or {}
    return info.get("plan")


def _one(name):
    def metric(episode, decision, outcome=None):
        d = _digest(decision)
        if d is None:
            return {name: None}
        return {name: metrics_from_digest(d, episode.truth)[name]}
    metric.__name__ = name
    metric.__doc__ = f"{name} from decision.info['plan'] (see module doc)."
    return metric


qsvo_accuracy = _one("qsvo_accuracy")
goal_top1 = _one("goal_top1")
goal_top5 = _one("goal_top5")
useful_precision = _one("useful_precision")
useful_recall = _one("useful_recall")

PLAN_METRICS = (qsvo_accuracy, goal_top1, goal_top5, useful_precision, useful_recall)


def plan_recognition(episode, decision, outcome=None) -> dict[str, float | None]:
    """All five plan-recognition metrics at once (no keys when the agent left no posterior digest, so agents
    without plan recognition keep their summary as it was)."""
    d = _digest(decision)
    if d is None:
        return {}
    return metrics_from_digest(d, episode.truth)


def _register() -> None:
    from .metrics import metric
    metric(plan_recognition, name="plan_recognition")


_register()
