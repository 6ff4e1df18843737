"""`plan-useful`: plan recognition alone. Hands over the object most probably useful for the inferred goal (the
nearest among near-ties), ignoring the sentence. A baseline for the full `fiser` agent, which adds the listener.

For a move_to or change_state sentence only the kind is read from it (what the robot is asked to do at all):
the (object, argument) pair most probably useful (P(pair ∈ A(g)) = Σ_g P(g | actions) [pair useful for g] over the
most probable goals, as fiser's context keeps them), plan recognition in the agent's goal space (as fiser's),
the shortest plan among near-ties."""
from __future__ import annotations

from ..evaluation.plan_metrics import plan_digest
from ..inference import infer_goals
from ..language.task_reading import read_task
from ..logic import load_domain
from ..planning.bfs import plan_handover
from ..planning.tasks import plan_task
from .registry import Decision, register


@register("plan-useful", description="plan recognition only: hands over the most probably useful object")
class PlanUsefulAgent:
    name = "plan-useful"
    privileged = False

    def __init__(self, tie: float = 0.02, goal_space: str | None = None):
        self.tie = tie
        self.domain = load_domain() if goal_space is None else load_domain().goal_space(goal_space)

    def act(self, observation, truth=None) -> Decision:
        task = read_task(observation.sentence, observation.world)
        if task is not None:
            return self.act_task(observation, task.kind.name)
        post = infer_goals(observation, self.domain)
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

    def act_task(self, observation, kind: str) -> Decision:
        from .fiser import CONTEXT_MASS, MAX_GOALS
        post = infer_goals(observation, self.domain)
        info = {"plan": plan_digest(post)}
        useful: dict = {}
        for i in post.most_probable(CONTEXT_MASS, MAX_GOALS):  # the goals fiser's listener hears it with
            for pair in post.pair_rewards(post.goals[i], kind).rewards:
                useful[pair] = useful.get(pair, 0.0) + float(post.probs[i])
        if not useful:
            return Decision([], None, dict(info, reason="no useful object"))
        best = max(useful.values())
        near = sorted(x for x, p in useful.items() if p >= best - self.tie)
        plan = plan_task(observation.world, kind, near)
        if plan is None:
            return Decision([], None, dict(info, reason="no plan"))
        return Decision(plan.actions, plan.target, info, argument=plan.argument)
