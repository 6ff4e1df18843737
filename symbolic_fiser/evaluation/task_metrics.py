"""Task-recognition metrics (issue 7), per episode.

* object_accuracy: the chosen object is in A(m) (`_objects_in_meaning`), whatever the plan did.
* argument_accuracy (tasks with an argument: move_to, change_state): the chosen (object, argument) pair,
  `Decision.target` and `Decision.argument`, is one of A(m)'s pairs (the right object with the right destination
  or verb).
* the failure breakdown, for episodes that did not succeed within the demo length, one cause each (shares of all
  episodes of a level, so they add up to 1 − success_at_demo):
  - fail_sentence: the sentence could not be read (the agent fell back to an uninformative reading; a sentence
    the lenient fallback reader read counts as read);
  - fail_goal: the object is wrong and plan recognition's top goal was not the true goal;
  - fail_object: the object is wrong although the top goal was right (the listener's part);
  - fail_plan: the object is right but the plan did not deliver it within the demo length.
* qsvo_accuracy_sentence / goal_top1_sentence: as qsvo_accuracy / goal_top1, but from the agent's posterior once
  the sentence is heard (``decision.info["task"]``: the fiser agents), where plan recognition alone has only the
  actions.
Agents without a target or a posterior digest get None where a figure does not apply; a failure of an agent that
infers no goal (heuristic, goal-oracle) is never put down to the goal.
"""
from __future__ import annotations

from .metrics import metric

FAILURES = ("fail_sentence", "fail_goal", "fail_object", "fail_plan")


def _top_goal_right(decision, truth) -> bool | None:
    digest = (decision.info or {}).get("plan")
    if digest is None or truth.goal is None:
        return None
    from .plan_metrics import metrics_from_digest
    return bool(metrics_from_digest(digest, truth)["goal_top1"])


@metric
def task_recognition(episode, decision, outcome) -> dict[str, float | None]:
    truth = episode.truth
    if not truth.meant:
        return {}
    right = decision.target in set(truth.meant)
    out: dict[str, float | None] = {"object_accuracy": float(right)}
    if getattr(truth, "argument", None) is not None:  # a task with an argument (a truth without one: bring-me)
        pairs = {tuple(p) for p in truth.meant_pairs}
        out["argument_accuracy"] = float((decision.target, getattr(decision, "argument", None)) in pairs)
    causes = dict.fromkeys(FAILURES, 0.0)
    if not outcome.success_at_demo:
        info = decision.info or {}
        if info.get("sentence_error") and not (info.get("listener") or {}).get("lenient"):
            causes["fail_sentence"] = 1.0  # unread (a sentence the lenient fallback read is judged as read)
        elif right:
            causes["fail_plan"] = 1.0
        else:
            goal_right = _top_goal_right(decision, truth)
            causes["fail_goal" if goal_right is False else "fail_object"] = 1.0
    out.update(causes)
    return out


@metric
def sentence_recognition(episode, decision, outcome) -> dict[str, float | None]:
    task = (decision.info or {}).get("task")
    if task is None or episode.truth.goal is None:
        return {}
    from .plan_metrics import metrics_from_digest
    m = metrics_from_digest(dict(task, useful={}), episode.truth)
    return {"qsvo_accuracy_sentence": m["qsvo_accuracy"], "goal_top1_sentence": m["goal_top1"]}
