"""Task-recognition metrics (issue 7), per episode.

* object_accuracy: the chosen object is in A(m) (`_objects_in_meaning`), whatever the plan did.
* the failure breakdown, for episodes that did not succeed within the demo length, one cause each (shares of all
  episodes of a level, so they add up to 1 − success_at_demo):
  - fail_sentence: the sentence could not be read (the agent fell back to an uninformative reading);
  - fail_goal: the object is wrong and plan recognition's top goal was not the true goal;
  - fail_object: the object is wrong although the top goal was right (the listener's part);
  - fail_plan: the object is right but the plan did not deliver it within the demo length.
Agents without a target or a posterior digest get None where a figure does not apply.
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
    causes = dict.fromkeys(FAILURES, 0.0)
    if not outcome.success_at_demo:
        if (decision.info or {}).get("sentence_error"):
            causes["fail_sentence"] = 1.0
        elif right:
            causes["fail_plan"] = 1.0
        else:
            goal_right = _top_goal_right(decision, truth)
            causes["fail_object" if goal_right else "fail_goal"] = 1.0
    out.update(causes)
    return out
