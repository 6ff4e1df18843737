"""How well a location order explains the human's actions: log P(actions | goal, order).

The generator's relaxed cost has operator-order quirks (`generation/relaxed.py`: the carry tie, the first branch
of "some y"), and the human's planner searches with that cost as its heuristic
(`generation/human_planner.py`: weighted A*, f = h + 0.7 g). So the order shapes the human's plan, e.g. which
bucket of several the objects go into, or whether the human walks to the ashcan with an empty hand, and the
observed actions carry evidence about it. `inference/rewards.generator_rewards` weights its sampled orders by
this evidence when `ModelConfig.order_evidence` is on.

The model, per pick-and-place chunk of the trajectory (the walks and opens up to a pick and on to the put that
follows; a trailing walk after the last put is a chunk too): the human serves one sub-goal of the goal (one
whose subject type is the picked object's, or whose target the picked object is; for the trailing walk any
unfinished one; equally likely among those whose planner explains the most steps of the chunk), and at each step takes one of the planner's own successor
actions (`human_planner._Problem.successors`) with P ∝ exp(−β · h(child)), h the relaxed cost under the order.
All children of a state share g, so this is the greedy reading of the A*'s f. The successors do not depend on
the order, so the steps that are scored (up to the first step that is not one of the planner's successors) are
the same for every order: only the h's differ, and orders that give the same h everywhere get the same value.
"""
from __future__ import annotations

import math

import numpy as np

from ..generation.human_planner import NoPlan, _Problem


def _segments(traj) -> list[tuple[int, int, str | None]]:
    """(first action, last action, picked object or None) per chunk of the trajectory."""
    out = []
    start = 0
    picked = None
    for i, a in enumerate(traj.actions):
        if a.verb == "pick" and picked is None:
            picked = a.target
        elif a.verb == "put":
            out.append((start, i, picked))
            start, picked = i + 1, None
    if start < traj.n:
        out.append((start, traj.n - 1, picked))
    return out


def _same(a, b) -> bool:
    return a.verb == b.verb and a.target == b.target and a.container == b.container


def _chunk_loglik(world, sg, order, actions, beta: float) -> tuple[int, float] | None:
    """(steps scored, Σ over them of log P(observed step | the planner's successors, h under `order`)): the
    steps up to the first one that is not a successor; None when the sub-goal's search cannot be set up."""
    try:
        problem = _Problem(world, sg, order)
    except NoPlan:
        return None
    state = problem.start()
    total = 0.0
    steps = 0
    for a in actions:
        children = list(problem.successors(state))
        chosen = None
        hs = np.empty(len(children))
        for k, (act, child) in enumerate(children):
            hs[k] = problem.h(child)
            if chosen is None and _same(problem.to_action(state, act), a):
                chosen = k
        if chosen is None:  # not one of the planner's steps for this sub-goal: stop scoring the chunk here
            break
        z = -beta * (hs - hs.min())
        total += float(z[chosen] - math.log(np.exp(z).sum()))
        steps += 1
        state = children[chosen][1]
    return steps, total


def order_loglik(traj, subgoals, order, beta: float = 2.0) -> float:
    """log P(the human's actions | the goal `subgoals`, the location order `order`) up to a term that is the
    same for every order (see the module docstring). `traj`: an `inference.likelihood.Trajectory`; `order`:
    name → rank, or a `generation.relaxed.TracedOrder` (the questions asked are recorded)."""
    total = 0.0
    for s0, s1, picked in _segments(traj):
        world = traj.states[s0]
        if world.human_holding is not None:
            continue
        unsat = [sg for sg in subgoals if not sg.satisfied(world)]
        if picked is not None:
            ptype = world[picked].type
            fits = [sg for sg in unsat if sg.subject_type == ptype or picked in sg.candidate_targets(world)]
        else:
            fits = unsat
        scored = [v for v in (_chunk_loglik(world, sg, order, traj.actions[s0:s1 + 1], beta) for sg in fits)
                  if v is not None and v[0] > 0]
        if scored:  # the sub-goals that explain the most steps of the chunk (the same under every order)
            most = max(k for k, _ in scored)
            parts = [v for k, v in scored if k == most]
            m = max(parts)
            total += m + math.log(sum(math.exp(v - m) for v in parts) / len(parts))
    return total
