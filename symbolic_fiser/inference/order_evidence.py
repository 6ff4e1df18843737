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

from ..generation.human_planner import NoPlan, _Problem, _SearchView
from ..generation.relaxed import relaxed_cost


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


def _walk(world, sg, actions):
    """The chunk's steps as the sub-goal's planner sees them: (problem, [(child states, index of the observed
    one)]) up to the first step that is not one of its successors (these do not depend on the order); None when
    the sub-goal's search cannot be set up on this world."""
    try:
        problem = _Problem(world, sg)
    except NoPlan:
        return None
    state = problem.start()
    steps = []
    for a in actions:
        children = list(problem.successors(state))
        chosen = next((k for k, (act, _) in enumerate(children) if _same(problem.to_action(state, act), a)), None)
        if chosen is None:  # not one of the planner's steps for this sub-goal: stop scoring the chunk here
            break
        steps.append((tuple(child for _, child in children), chosen))
        state = children[chosen][1]
    return problem, steps



def _choice_loglik(hs: np.ndarray, chosen: int, beta: float) -> float:
    """log P(the child `chosen` | its siblings' costs `hs`): a Boltzmann choice at rationality `beta`."""
    z = -beta * (hs - hs.min())
    return float(z[chosen] - math.log(np.exp(z).sum()))


def _log_mean_exp(parts) -> float:
    """log of the mean of exp(parts): a chunk's walks are equally likely readings of it."""
    m = max(parts)
    return m + math.log(sum(math.exp(v - m) for v in parts) / len(parts))

class OrderEvidence:
    """order → log P(the human's actions | the goal `subgoals`, that location order), up to a term that is the
    same for every order (see the module docstring). `traj`: an `inference.likelihood.Trajectory`; the order:
    name → rank, or a `generation.relaxed.TracedOrder` (the questions asked are recorded). The steps and the
    planner's successors are found once (at the first call); each order costs the relaxed costs of the
    successors."""

    def __init__(self, traj, subgoals, beta: float = 2.0):
        self.traj = traj
        self.subgoals = tuple(subgoals)
        self.beta = beta
        self._chunks: list[list] | None = None

    @property
    def chunks(self) -> list[list]:
        """Per chunk: [(problem, steps)] of the sub-goals that explain it best (see `_walk`)."""
        if self._chunks is None:
            self._chunks = self._find_chunks()
        return self._chunks

    def _find_chunks(self) -> list[list]:
        traj, subgoals = self.traj, self.subgoals
        chunks = []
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
            walks = [w for w in (_walk(world, sg, traj.actions[s0:s1 + 1]) for sg in fits) if w and w[1]]
            if walks:  # the sub-goals that explain the most steps of the chunk (the same under every order)
                most = max(len(steps) for _, steps in walks)
                chunks.append([w for w in walks if len(w[1]) == most])
        return chunks

    def __call__(self, order) -> float:
        total = 0.0
        for walks in self.chunks:
            parts = []
            for problem, steps in walks:
                ll = 0.0
                for children, chosen in steps:
                    hs = np.array([relaxed_cost(_SearchView(problem, c), problem.world, (problem.sg,), order)
                                   for c in children], dtype=float)
                    ll += _choice_loglik(hs, chosen, self.beta)
                parts.append(ll)
            total += _log_mean_exp(parts)
        return total


def order_loglik(traj, subgoals, order, beta: float = 2.0) -> float:
    """`OrderEvidence(traj, subgoals, beta)(order)`, for one order."""
    return OrderEvidence(traj, subgoals, beta)(order)


class RankEvidence:
    """rank → log P(the human's actions | the goal `subgoals`, that operator order), for a goal the generator
    plans and scores with h_FF (`inference.pair_rewards.ff_scored`), up to a term the same for every rank.

    The generator draws one operator order per episode and uses it both to plan the human
    (generation/general.py: `HumanDomain(w0, subgoals, rank=rank)`, weighted A* on h_FF per sub-goal) and to score
    the robot's operators (the same `rank`); the benchmark's own generator does the same in one process (one
    operator list and one set order for `solve_goal` and `get_robot_operators_upon_goal`). So the human's actions
    carry evidence about the rank that decides the tables' ties. The model is `OrderEvidence`'s with h_FF for
    the relaxed cost: per pick-and-place chunk (`_segments`), the human serves one of the sub-goals that fit it
    (equally likely), and at each step takes one of the STRIPS domain's successors (`HumanDomain.successors`)
    with P ∝ exp(−β · h_FF(child, the sub-goal's clauses)) under the rank. The successors and the observed
    child do not depend on the rank (found once, on the domain in the world's order); a step whose observed
    world is not one of them (an action outside the domain's tracked objects) ends the chunk's scoring.
    `branch`: the h_FF extraction rule (`HumanDomain`'s), the one the tables are scored with."""

    def __init__(self, traj, subgoals, beta: float = 2.0, branch: str = "earliest"):
        self.traj = traj
        self.subgoals = tuple(subgoals)
        self.beta = beta
        self.branch = branch
        self._chunks: list | None = None

    @property
    def chunks(self) -> list:
        """Per chunk: [(sub-goal index, [(child states, index of the observed one)])] of the fitting sub-goals
        (rank-free)."""
        if self._chunks is None:
            self._chunks = self._find_chunks()
        return self._chunks

    def _domain(self, rank=None):
        from ..planning.human_strips import HumanDomain
        return HumanDomain(self.traj.states[0], self.subgoals, rank=rank, branch=self.branch)

    def _find_chunks(self) -> list:
        traj, subgoals = self.traj, self.subgoals
        if not subgoals or traj.n == 0:
            return []
        try:
            dom = self._domain()
        except Exception:  # a goal the STRIPS domain cannot be grounded for: no evidence
            return []
        states = [dom.state_of(w) for w in traj.states]
        steps: list = []
        for i in range(traj.n):
            children = [child for _, child in dom.successors(states[i])]
            chosen = next((k for k, c in enumerate(children) if c == states[i + 1]), None)
            steps.append(None if chosen is None or len(children) < 2 else (tuple(children), chosen))
        chunks = []
        for s0, s1, picked in _segments(traj):
            world = traj.states[s0]
            if world.human_holding is not None:
                continue
            unsat = [k for k, sg in enumerate(subgoals) if not sg.satisfied(world)]
            if picked is not None:
                ptype = world[picked].type
                fits = [k for k in unsat if subgoals[k].subject_type == ptype
                        or picked in subgoals[k].candidate_targets(world)]
            else:
                fits = unsat
            scored = []
            for i in range(s0, s1 + 1):
                if steps[i] is None:
                    if not any(c == states[i + 1] for _, c in dom.successors(states[i])):
                        break  # not one of the domain's steps: stop scoring the chunk here
                    continue  # a forced step (one successor) says nothing
                scored.append(steps[i])
            if fits and scored:
                chunks.append([(k, scored) for k in fits])
        return chunks

    def __call__(self, rank) -> float:
        if not self.chunks:
            return 0.0
        dom = self._domain(rank)
        clauses = {}
        total = 0.0
        for walks in self.chunks:
            parts = []
            for k, steps in walks:
                if k not in clauses:
                    clauses[k] = dom.clauses([self.subgoals[k]])
                cl = clauses[k]
                ll = 0.0
                for children, chosen in steps:
                    hs = np.array([min(dom.ff(c, cl), 10 ** 3) for c in children], dtype=float)
                    ll += _choice_loglik(hs, chosen, self.beta)
                parts.append(ll)
            total += _log_mean_exp(parts)
        return total
