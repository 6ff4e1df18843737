"""`plan-useful`: plan recognition alone. Hands over the object most probably useful for the inferred goal (the
nearest among near-ties), ignoring the sentence. A baseline for the full `fiser` agent, which adds the listener."""
from __future__ import annotations

from ..evaluation.plan_metrics import plan_digest
from ..inference import infer_goals
from ..planning.bfs import plan_handover
from .registry import Decision, register


@register("plan-useful", description="plan recognition only: hands over the most probably useful object")
class PlanUsefulAgent:
    name = "plan-useful"
    privileged = False

    def __init__(self, tie: float = 0.02):
        self.tie = tie

    def act(self, observation, truth=None) -> Decision:
        post = infer_goals(observation)
        info = {"plan": plan_digest(post)}
        useful = post.useful_objects()
        if not useful:
            return Decision([], None, dict(info, reason="no useful object"))
        best = max(useful.values())
        near = sorted(x for x, p in useful.items() if p >= best - self.tie)
        plan = plan_handover(observation.world, near)
        if plan is None:
            return Decision([], None, dict(info, reason="no plan"))
        return Decision(plan.actions, plan.target, info)
