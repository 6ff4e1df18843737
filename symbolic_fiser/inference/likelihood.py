"""P(observed human actions | goal): a near-rational, sub-goal-by-sub-goal human (spec section 5, step 3).

The model works on pick-and-place *chunks* (walk, open, pick x, walk, open, put x into/onto C), which is the
level at which the human's choices carry information; the walks and opens inside a chunk follow from the object
and the container. Under a goal g:

* Which sub-goal the human serves: the one in progress if it is not finished (the benchmark plans sub-goals one
  after another, in a random order), otherwise any unfinished one, uniformly.
* Which object: Boltzmann over the sub-goal's objects still to place, ∝ exp(−β · cost of fetching it from where
  the human stands), since the rest of the sub-goal's plan costs about the same whichever object comes first.
* Where it goes: the sub-goal's target (for "some y of type B": the box already in use, or any such box).
  Moving a target receptacle itself (carrying the ashcan to the cans) is a less likely, allowed chunk.
* A chunk no sub-goal explains (or one that undoes progress) gets the noise floor η · P(any object, anywhere),
  so one odd action never zeroes a goal.
* The end of the trajectory: a trailing walk with an empty hand is the first step of the next fetch (it must lead
  to an object the goal still needs); stopping right after finishing a ∀ sub-goal is only possible when an ∃x
  sub-goal comes next (the benchmark never stops just before a new ∀ sub-goal; a state action after that put
  is the next sub-goal begun, so a stop after it is not "right after"); a goal already achieved is
  (nearly) impossible; and the cut-off rule ties the number of observed actions n to the whole plan length
  L = n + remaining cost: the stop step is uniform on [⌊(L−4)/2⌋, L−5] and the human stops at the first
  empty-handed step after it.
* The whole benchmark's state actions (toggle, heat, cool, slice, soak, clean), the picks of tools and of objects
  carried to an appliance, their puts, and a trailing walk towards a state's place are scored against the
  sub-goals that still need states (`inference.state_evidence`); on pick-and-place goals they get the noise
  floor, and on goals without states nothing here changes.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..actions.human import STATE_EFFECTS, replay
from ..planning.cost import CostModel, has_states, implied_slots, type_index
from ..ranking import TOL
from .state_evidence import state_act, state_close, state_pick, state_put, state_walk


@dataclass(frozen=True)
class ModelConfig:
    beta: float = 1.0  # human's rationality over which object to fetch next (per action of extra cost)
    noise: float = 0.02  # η: share of chunks not explained by the goal
    put_slip: float = 0.01  # a fetched object put somewhere else than the sub-goal's target
    target_move: float = 0.2  # chance that a chunk carries a target receptacle rather than an object
    done_floor: float = 1e-4  # likelihood of a goal that is already achieved when the human stops
    cutoff: bool = True  # use the cut-off rule on the trajectory length
    cutoff_noise: float = 0.05
    # the remaining plan length's error kernel: ((d, weight), ...) with L = n + remaining + d
    cutoff_kernel: tuple = ((-2, 1.0), (-1, 2.0), (0, 3.0), (1, 2.0), (2, 1.0))
    # the kernel when the trajectory ends with a trailing walk (an empty-handed walk after the last put or state
    # action); None: `cutoff_kernel`. That walk is the next fetch's first move, which the remaining plan counts
    # again, so there L − (n + remaining) is −1 most often (docs/plan-recognition.md, "The cut-off kernel")
    cutoff_kernel_trailing: tuple | None = None
    reward_beta: float = 3.0  # spec section 5 step 5: P(m | g) ∝ exp(3 · reward); used for the sub-goal posterior
    ff_carry_tie: float = 0.5  # P(the benchmark's FF count takes the carry-the-receptacle detour) when it ties
    prior: str = "template"  # "template": uniform over templates, then over a template's groundings; "uniform"
    # which object next: "ff" scores each candidate as the generator's weighted A* sees it (relaxed cost of the
    # sub-goal after the chunk + g_weight · the chunk's length); "fetch": the cost of fetching it only
    choice: str = "ff"
    choice_beta: float = 2.0  # rationality of the "ff" choice (per unit of f)
    g_weight: float = 0.7  # the human's A* weight on the cost so far (spec section 5 step 3)
    # weight the reward tables' sampled location orders by how well each explains the human's actions
    # (`inference.order_evidence`), for the goals the agent gives enough weight; False: equal weights (the
    # default since the pre-committed comparison in docs/plan-recognition.md, "Order evidence")
    order_evidence: bool = True
    order_beta: float = 2.0  # rationality of the human's step choice under an order (per unit of relaxed cost)
    # end-of-trajectory and carry evidence, as the generator's planner acts (docs/plan-recognition.md, "Trailing
    # evidence"): a carried target receptacle is set down where its sub-goal's objects still to place lie (and
    # makes that sub-goal the one in progress); containers opened after the last put are on the way to the
    # object fetched next. False: a carry may end at any location, trailing opens say nothing
    end_evidence: bool = True
    # when the human carries a target receptacle (docs/plan-recognition.md, "When the human carries the target
    # receptacle"): standing empty-handed where a carriable target receptacle of sub-goal j rests, the chunk is a
    # carry with probability carry_share if at least two of j's subjects still to place lie all at one other
    # location (none where the human stands), else carry_floor. False: a fixed share target_move anywhere
    carry_rule: bool = True
    # the cut-off's remaining plan after a trailing walk that ended where an object of an unfinished sub-goal
    # lies: that walk is the fetch's first move, already among the n observed actions, so one less remains
    walked_rest: bool = False
    # which containers a trailing walk may have opened (with end_evidence): "any": those of any object the
    # sub-goal still needs (the planner opens a subject's container and may then fetch another subject first;
    # the default since the pre-committed comparison in docs/plan-recognition.md, "Opens on a trailing walk");
    # "next": only those on the way to the object it fetches
    trailing_opens: str = "any"
    carry_share: float = 0.67
    carry_floor: float = 0.02


class Trajectory:
    """The observed actions with every intermediate world and its cost model (shared by all goals)."""

    def __init__(self, observation):
        self.actions = tuple(observation.actions)
        world = observation.world
        start = observation.initial_world
        if self.actions and start.human_at is None:
            start = start.with_human(at=self.actions[0].location)
        self.states = replay(start.with_human(holding=None), self.actions)
        # the last state's human position comes from the actions; keep the observed world's objects
        self.final = world
        by_type = type_index(self.states[0])
        self.models = [CostModel(self.states[0], by_type)]
        for a, w in zip(self.actions, self.states[1:]):
            self.models.append(CostModel(w, by_type, self.models[-1], _changed(a, w)))
        self.n = len(self.actions)
        w0 = self.states[0]
        self.n_movable = max(1, len(w0.movables))
        self.n_containers = max(1, sum(1 for o in w0 if o.child_relation is not None))
        self.n_locations = max(1, len(w0.locations))
        self.n_openable = max(1, sum(1 for o in w0 if o.openable))
        holding = [w.human_holding is not None for w in self.states]
        self.hand_empty = [not h for h in holding]
        puts = [i for i, a in enumerate(self.actions) if a.verb == "put"]
        self.last_put = puts[-1] if puts else -1
        acts = [i for i, a in enumerate(self.actions) if a.verb in STATE_EFFECTS]
        # where the trailing walk starts: after the last put or state action (a state action is not a walk)
        self.last_step = max([self.last_put] + acts)
        # the noise floor's choices for a state action: any object that has a state, any state verb
        self.n_state_options = max(1, sum(1 for o in w0 if o.states) * len(STATE_EFFECTS))
        # chunk starts: the state index where each fetch begins (after the previous put)
        self.chunk_start: dict[int, int] = {}
        start_i = 0
        for i, a in enumerate(self.actions):
            if a.verb == "pick":
                self.chunk_start[i] = start_i
            elif a.verb == "put":
                start_i = i + 1

    def noise_chunk(self) -> float:
        return 1.0 / self.n_movable / self.n_containers


def _changed(action, world) -> frozenset[str] | None:
    """Objects whose cost facts an action may change (None: any). A pick or put moves its object and whatever
    is in or on it; an open or close changes the way to the container's contents: the object acted on and
    everything below it, in `world` (after the action). A move changes no object."""
    if action.verb == "move":
        return frozenset()
    if action.verb in STATE_EFFECTS:  # states of the object and of the place (an appliance switched off)
        return frozenset((action.target, action.location))
    if action.verb not in ("pick", "put", "open", "close"):
        return None
    out = {action.target}
    if world[action.target].child_relation is None:  # holds nothing (most picks and puts)
        return frozenset(out)
    stack = [action.target]
    while stack:
        for x in world.contents(stack.pop()):
            if x not in out:
                out.add(x)
                stack.append(x)
    return frozenset(out)


def _softmax_fetch(model: CostModel, needed, at, beta) -> dict[str, float]:
    if not needed:
        return {}
    costs = np.array([model.fetch_cost(x, at) for x in needed], dtype=float)
    w = np.exp(-beta * (costs - costs.min()))
    w /= w.sum()
    return dict(zip(needed, w.tolist()))


def _choose_next(model: CostModel, part, at, cfg: ModelConfig) -> dict[str, float]:
    """P(the human fetches x next | the sub-goal `part` is the one in progress), over its candidates."""
    needed = part.candidates
    if cfg.choice == "fetch" or not needed:
        return _softmax_fetch(model, needed, at, cfg.beta)
    if cfg.choice != "ff":
        raise ValueError(f"unknown choice model {cfg.choice!r}: use 'ff' or 'fetch'")
    T = part.target_location
    fetch = {x: model.fetch(x) for x in needed}
    exists = part.exists_type is not None
    f = np.empty(len(needed))
    for k, x in enumerate(needed):
        fx = fetch[x]
        chunk = int(fx.location != at) + len(fx.closed) + int(fx.location != T)
        if exists:
            h = 0
        else:  # the rest of the sub-goal once x is in place (the human stands at the target then)
            locs = set()
            opens = set()
            for y, fy in fetch.items():
                if y != x:
                    locs.add(fy.location)
                    opens |= fy.closed
            locs.discard(T)
            locs.discard(None)
            h = len(locs) + len(opens - fx.closed - part.target_closed)
        f[k] = h + cfg.g_weight * chunk
    w = np.exp(-cfg.choice_beta * (f - f.min()))
    w /= w.sum()
    return dict(zip(needed, w.tolist()))


def _carry_split(sub, model: CostModel, at: str | None, cfg: ModelConfig) -> tuple[float, tuple[str, ...]]:
    """(P(the chunk that starts here is a carry of a target receptacle of `sub`), the receptacles it may carry)
    for a human standing empty-handed at `at` in `model`'s world, under `carry_rule`."""
    w = model.world
    subjects = model.of_type(sub.subject_type)
    here = () if at is None else tuple(
        t for t in model.candidate_targets(sub)
        if t not in subjects and not w[t].is_location and w[t].movable and w[t].container == at)
    if not here:
        return 0.0, ()
    locs = set()
    n = 0
    for x in subjects:
        if sub.target is not None and model.placed(x, sub, sub.target):
            continue  # already in place (for "some y" every subject counts, as the planner counts them)
        loc = model.fetch(x).location
        if loc is None:
            continue
        locs.add(loc)
        n += 1
    concentrated = n >= 2 and len(locs) == 1 and at not in locs
    return (cfg.carry_share if concentrated else cfg.carry_floor), here


def _carry_pick(sub, model: CostModel, at: str | None, target: str, cfg: ModelConfig) -> tuple[float, float]:
    """(the factor on a fetch's probability, the probability of picking `target` to carry it) at a chunk start."""
    w = model.world
    cands = model.candidate_targets(sub)
    if not cfg.carry_rule:  # the old fixed share
        movable = target in cands and w[target].movable
        return 1 - cfg.target_move, (cfg.target_move / len(cands) if movable else 0.0)
    q, here = _carry_split(sub, model, at, cfg)
    if target in here:
        return 1 - q, q / len(here)
    if target in cands and w[target].movable:  # a target receptacle picked where the planner would not carry it
        return 1 - q, cfg.carry_floor / len(cands)
    return 1 - q, 0.0


def _fetch_share(sub, model: CostModel, at: str | None, cfg: ModelConfig) -> float:
    """P(the chunk that starts here, with an empty hand at `at`, is a fetch rather than a carry of a target
    receptacle of `sub`), as the trailing walk needs it (without `carry_rule` the walk is not discounted)."""
    return 1 - _carry_split(sub, model, at, cfg)[0] if cfg.carry_rule else 1.0


def _has_candidate_at(model: CostModel, part, dest: str | None) -> bool:
    """Does an object the sub-goal `part` may fetch next lie at `dest` (in `model`'s world)?"""
    return any(model.fetch(x).location == dest for x in part.candidates)


def _carry_put(part, model: CostModel, dest: str, is_location: bool, cfg: ModelConfig) -> float:
    """P(a carried target receptacle of the sub-goal `part` (at the chunk start, `model`) is set down at `dest`)."""
    if not cfg.end_evidence:
        return 1.0 / model_locations(model) if is_location else cfg.put_slip
    dests = {model.fetch(x).location for x in part.candidates} - {None}
    if dest in dests:
        return (1 - cfg.put_slip) / len(dests)
    return cfg.put_slip / model_locations(model) if is_location else cfg.put_slip


def model_locations(model: CostModel) -> int:
    return max(1, len(model.world.locations))


def _trailing_opens(traj: "Trajectory", start: int) -> frozenset[str]:
    """Containers the human opened after the last put (from state `start` on)."""
    return frozenset(a.target for a in traj.actions[start:] if a.verb == "open")


def _opens_fit(opened: frozenset, model: CostModel, part, cfg: ModelConfig):
    """x -> whether the containers `opened` on the trailing walk fit fetching x next for the sub-goal `part`."""
    if not opened:
        return lambda x: True
    if cfg.trailing_opens == "next":
        return lambda x: opened <= model.fetch(x).closed
    if cfg.trailing_opens != "any":
        raise ValueError(f"unknown trailing_opens {cfg.trailing_opens!r}: use 'next' or 'any'")
    union = frozenset().union(*(model.fetch(y).closed for y in part.candidates))
    ok = opened <= union
    return lambda x: ok


def _split(part) -> tuple[float, float]:
    """(share of a pick that fetches for the placement, share that serves the states) for a sub-goal: a sub-goal
    with both left splits its picks evenly; a pick-and-place one gives the placement all of it."""
    if not part.states:
        return 1.0, 0.0
    if not part.candidates:
        return 0.0, 1.0
    return 0.5, 0.5


def _current(parts, active) -> dict[int, float]:
    unsat = [j for j, p in enumerate(parts) if not p.satisfied]
    if active is not None and active in unsat:
        return {active: 1.0}
    if not unsat:
        return {}
    return {j: 1.0 / len(unsat) for j in unsat}


def goal_loglik(goal, traj: Trajectory, cfg: ModelConfig) -> np.ndarray:
    """Per-action log-likelihood contributions for one goal (length n; the end terms go on the last action).
    The reference form, goal by goal; `loglik_matrix_fast` computes the same for all goals at once."""
    n = traj.n
    out = np.zeros(n)
    subs = goal.subgoals
    eta = cfg.noise
    active: int | None = None
    pick_mass: dict[tuple[int, str], float] = {}
    carry_from: dict = {}
    pick_total = 0.0
    completed_last = False
    for i, a in enumerate(traj.actions):
        if a.verb == "pick":
            s0 = traj.chunk_start[i]
            m0 = traj.models[s0]
            parts = m0.parts(goal)
            at = traj.states[s0].human_at
            cur = _current(parts, active)
            pick_mass = {}
            carry_from = {}
            for j, pj in cur.items():
                p = parts[j]
                soft = _choose_next(m0, p, at, cfg)
                keep, carry = _carry_pick(subs[j], m0, at, a.target, cfg)
                share, sshare = _split(p)
                if a.target in soft:
                    pick_mass[(j, "fetch")] = pj * soft[a.target] * keep * share if p.states else \
                        pj * soft[a.target] * keep
                if carry > 0:
                    pick_mass[(j, "carry")] = pj * carry
                    carry_from[j] = (p, m0)
                if sshare > 0:
                    qs = state_pick(p, m0, a.target, at, cfg.beta)
                    if qs > 0:
                        pick_mass[(j, "state")] = pj * qs * sshare
                        carry_from[j] = (p, m0)
            pick_total = sum(pick_mass.values())
            p_pick = (1 - eta) * pick_total + eta / traj.n_movable
            out[i] = math.log(p_pick)
        elif a.verb == "put":
            m_before = traj.models[i]
            m_after = traj.models[i + 1]
            joint = {}
            for (j, kind), mass in pick_mass.items():
                sub = subs[j]
                if kind == "carry":
                    part0, model0 = carry_from[j]
                    pp = _carry_put(part0, model0, a.container, traj.states[i][a.container].is_location, cfg)
                elif kind == "state":
                    part0, model0 = carry_from[j]
                    pp = state_put(part0, model0, a, traj.states[i], cfg.put_slip)
                else:
                    pp = _put_prob(sub, a, traj.states[i], m_before, cfg)
                joint[(j, kind)] = mass * pp
            chunk = sum(joint.values())
            p_pick = (1 - eta) * pick_total + eta / traj.n_movable
            p_all = (1 - eta) * chunk + eta * traj.noise_chunk()
            out[i] = math.log(p_all) - math.log(p_pick)
            completed_last = False
            if joint:
                (jbest, kind), best = max(joint.items(), key=lambda kv: kv[1])
                if (1 - eta) * best > eta * traj.noise_chunk():
                    parts_a = m_after.parts(goal)
                    if kind == "state":  # a tool or an object carried for its state: that sub-goal goes on
                        # (the one in progress, if it explains the chunk too: a tool's put says nothing new; nor
                        # when a state action during the chunk made another unfinished sub-goal the one in progress)
                        # (a tie among several sub-goals leaves none in progress: their order is no evidence)
                        part0, model0 = carry_from[jbest]
                        tool = a.target in model0.state_tools(part0.states)
                        tied = sum(1 for (_, k), v in joint.items() if k == "state" and v >= best - TOL) > 1
                        if active is not None and joint.get((active, "state"), 0.0) > 0:
                            pass
                        elif tool and active is not None and not parts_a[active].satisfied:
                            pass
                        elif parts_a[jbest].satisfied:
                            pass
                        else:
                            active = None if tied else jbest
                    elif kind == "carry":
                        active = jbest
                    elif parts_a[jbest].satisfied:
                        active = None
                        completed_last = True
                    else:
                        active = jbest
            pick_mass, pick_total = {}, 0.0
        elif a.verb == "close":
            parts = traj.models[i].parts(goal)
            ok = any(subs[j].target_closed and p.target == a.target and not p.needed
                     for j, p in enumerate(parts)) or any(state_close(p, a) for p in parts if not p.satisfied)
            out[i] = math.log((1 - eta) * ok + eta / traj.n_openable)
        elif a.verb in STATE_EFFECTS:
            m = traj.models[i]
            qs = [state_act(p, m, a) if not p.satisfied else 0.0 for p in m.parts(goal)]
            q = max(qs, default=0.0)
            out[i] = math.log((1 - eta) * q + eta / traj.n_state_options)
            completed_last = False  # the human went on after the put that finished a sub-goal: no stop there
            if q > 0:  # the action shows which sub-goal the human serves (the one in progress stays on a tie;
                # a tie among others leaves none in progress: the order of the goal's sub-goals is no evidence)
                if active is None or qs[active] < q - TOL:
                    tied = [j for j, v in enumerate(qs) if v >= q - TOL]
                    jbest = tied[0]
                    active = None if len(tied) > 1 or traj.models[i + 1].parts(goal)[jbest].satisfied else jbest
                elif traj.models[i + 1].parts(goal)[active].satisfied:
                    active = None
    if n == 0:
        return out
    final_model = traj.models[-1]
    parts_f = final_model.parts(goal)
    end = 0.0
    if all(p.satisfied for p in parts_f):
        end += math.log(cfg.done_floor)
    else:
        k = traj.last_step
        trailing = k < n - 1
        if trailing:  # a trailing walk / opens with an empty hand: the start of the next fetch
            s0 = k + 1
            m0 = traj.models[s0]
            parts = m0.parts(goal)
            at = traj.states[s0].human_at
            dest = traj.states[-1].human_at
            cur = _current(parts, active)
            opened = _trailing_opens(traj, s0) if cfg.end_evidence else frozenset()
            p = 0.0
            for j, pj in cur.items():
                soft = _choose_next(m0, parts[j], at, cfg)
                keep = _fetch_share(subs[j], m0, at, cfg)
                fits = _opens_fit(opened, m0, parts[j], cfg)
                pf = keep * sum(v for x, v in soft.items() if m0.fetch(x).location == dest and fits(x))
                if parts[j].states:
                    share, sshare = _split(parts[j])
                    pf = share * pf + sshare * state_walk(parts[j], m0, dest)
                p += pj * pf
            end += math.log((1 - eta) * p + eta / traj.n_locations)
        elif completed_last:  # stopped right after finishing a sub-goal: only before an ∃x sub-goal
            unsat = [j for j, q in enumerate(parts_f) if not q.satisfied]
            share = sum(1 for j in unsat if subs[j].quantifier != "forall") / max(1, len(unsat))
            end += math.log((1 - eta) * share + eta)
        if cfg.cutoff:
            rem = final_model.plan_cost(goal)
            if cfg.walked_rest and trailing and _walked_to_next(traj, parts_f, goal):
                rem = max(0, rem - 1)
            p_cut = _cutoff_prob(traj, rem, cfg)
            if trailing and completed_last:  # the walk starts a new sub-goal: blocked before it if that is ∀
                unsat = [j for j, q in enumerate(parts_f) if not q.satisfied]
                p_all = sum(1 for j in unsat if subs[j].quantifier == "forall") / max(1, len(unsat))
                p_cut = p_all * _cutoff_prob(traj, rem, cfg, blocked=True) + (1 - p_all) * p_cut
            end += math.log(p_cut)
    out[n - 1] += end
    return out


def _walked_to_next(traj: "Trajectory", parts_f, goal) -> bool:
    """Did the trailing walk end where an object still to place for one of the goal's unfinished sub-goals lies
    (at the start of the walk)?"""
    s0 = traj.last_step + 1
    m0 = traj.models[s0]
    dest = traj.states[-1].human_at
    parts0 = m0.parts(goal)
    return any(not q.satisfied and _has_candidate_at(m0, p0, dest) for p0, q in zip(parts0, parts_f))


def _put_prob(sub, a, world, model: CostModel, cfg: ModelConfig) -> float:
    c = a.container
    if a.relation != sub.relation:
        return cfg.put_slip
    if sub.target is not None:
        return 1 - cfg.put_slip if c == sub.target else cfg.put_slip
    if world[c].type != sub.target_type:
        return cfg.put_slip
    cands = [t for t in model.candidate_targets(sub) if t != a.target]
    used = [t for t in cands if any(model.placed(x, sub, t) for x in model.of_type(sub.subject_type))]
    if used:
        return 1 - cfg.put_slip if c in used else cfg.put_slip
    return (1 - cfg.put_slip) / max(1, len(cands))


def _cutoff_prob(traj: Trajectory, remaining: int, cfg: ModelConfig, blocked: bool = False) -> float:
    """P(the human stops after exactly n actions | remaining plan cost). The stop step s is uniform on
    [⌊(L−4)/2⌋, L−5] and the human stops at the first allowed position ≥ s, so n is hit by the s in
    (previous allowed position, n]. `blocked`: the previous empty-handed position (just before the trailing walk)
    was not allowed, because that walk starts a new ∀ sub-goal."""
    return _cutoff_probs(traj, [remaining], cfg, blocked)[remaining]


def _cutoff_probs(traj: Trajectory, remaining, cfg: ModelConfig, blocked: bool = False) -> dict[int, float]:
    """`_cutoff_prob` for each of the values `remaining` (ints), as {value: P}."""
    n = traj.n
    empty = [m for m in range(n) if traj.hand_empty[m]]
    if blocked and empty and empty[-1] == n - 1:
        empty = empty[:-1]
    prev = max(empty, default=-1)
    trailing = traj.last_step < n - 1
    kernel = cfg.cutoff_kernel_trailing if trailing and cfg.cutoff_kernel_trailing is not None else cfg.cutoff_kernel
    weights = dict(kernel)
    return {r: _cutoff_at(n, prev, r, weights, cfg) for r in remaining}


def _cutoff_at(n: int, prev: int, remaining: int, weights: dict, cfg: ModelConfig) -> float:
    total = 0.0
    for d, wgt in weights.items():
        L = n + max(0, remaining + d)
        lo = int((L - 4) / 2)
        hi = max(lo, L - 5)
        if L < 5:
            lo = hi = 0
        hits = max(0, min(hi, n) - max(lo, prev + 1) + 1)
        total += wgt * hits / (hi - lo + 1)
    p = total / sum(weights.values())
    return (1 - cfg.cutoff_noise) * p + cfg.cutoff_noise * 0.02


def loglik_matrix(goals, traj: Trajectory, cfg: ModelConfig) -> np.ndarray:
    """(n_actions, n_goals) per-action log-likelihood contributions."""
    if not goals:
        return np.zeros((traj.n, 0))
    return np.stack([goal_loglik(g, traj, cfg) for g in goals], axis=1)


# -- the vectorised form: the same model, sub-goals interned once, goals as index sets ---------------------------
class GoalIndex:
    """Goals as rows of sub-goal ids (padded with −1), over the distinct sub-goals of all goals."""

    def __init__(self, goals, reads=None):
        """`reads`: sub-goal → the types a sub-goal with states depends on (`CostModel.state_reads`); they
        count as mentioned by it (see `mentioning`)."""
        # Groundings of one template share their sub-goal objects, so sub-goals are told apart by object
        # identity first (vectorised), then the distinct objects by value (ids in order of first use).
        if hasattr(goals, "index_table"):  # a `logic.goal_list.GoalList`: the same table, its goals not made
            self.subgoals, self.G = goals.index_table()
        else:
            flat = [s for g in goals for s in g.subgoals]
            lens = np.array([len(g.subgoals) for g in goals], dtype=np.int64)
            objs = np.fromiter(map(id, flat), dtype=np.int64, count=len(flat))
            _, first, inverse = np.unique(objs, return_index=True, return_inverse=True)
            ids: dict = {}
            sid_list = [0] * len(first)
            first_l = first.tolist()  # plain ints: indexing a list with numpy scalars is slow
            for u in np.argsort(first, kind="stable").tolist():
                sid_list[u] = ids.setdefault(flat[first_l[u]], len(ids))
            sid_of_obj = np.array(sid_list, dtype=np.int64)
            self.subgoals = list(ids)
            k = max(int(lens.max(initial=1)), 1)
            self.G = np.full((len(goals), k), -1, dtype=np.int64)
            starts = np.cumsum(lens) - lens
            rows = np.repeat(np.arange(len(goals)), lens)
            self.G[rows, np.arange(len(objs)) - starts[rows]] = sid_of_obj[inverse.reshape(-1)]
        self.valid = self.G >= 0
        self.Gc = np.where(self.valid, self.G, 0)  # safe for indexing; mask with `valid`
        self.n_sub = len(self.subgoals)
        self.Gx = np.where(self.valid, self.G, self.n_sub)  # padding -> one slot past the sub-goals (`gather`)
        # sub-goals the human may stop just before (the benchmark blocks a stop only before a sub-goal whose
        # formula has a forall: v2's ∀ shapes; ∃x, a concrete subject and a state of one object do not)
        self.exists = np.array([s.quantifier != "forall" for s in self.subgoals] or [False])
        # sub-goals that ask for states: their facts read tools and appliances anywhere, so every action
        # touches them (see SubgoalStates), and every pick and state action is scored against them
        self.stateful = frozenset(sid for sid, s in enumerate(self.subgoals) if has_states(s))
        # sub-goal ids by the types (subject or target) and the target names they mention
        self.by_type: dict[str, set[int]] = {}
        self.by_target: dict[str, set[int]] = {}
        for sid, s in enumerate(self.subgoals):
            self.by_type.setdefault(s.subject_type, set()).add(sid)
            self.by_type.setdefault(s.target_type, set()).add(sid)
            if s.target is not None:
                self.by_target.setdefault(s.target, set()).add(sid)
            if reads is not None and sid in self.stateful:
                for t in reads(s):
                    self.by_type.setdefault(t, set()).add(sid)

    def rows_with(self, mask_sub: np.ndarray) -> np.ndarray:
        """The goals (row indices, ascending) that have a sub-goal where `mask_sub` (over sub-goal ids) holds."""
        ext = np.zeros(self.n_sub + 1, dtype=bool)
        ext[:-1] = mask_sub[:self.n_sub]
        if not ext.any():
            return np.zeros(0, dtype=np.int64)
        return np.flatnonzero(ext[self.Gx].any(axis=1))

    def gather_rows(self, per_sub: np.ndarray, rows: np.ndarray, fill=0):
        """`gather` on the goals `rows` only."""
        if len(per_sub) != self.n_sub:
            return np.where(self.valid[rows], per_sub[self.Gc[rows]], fill)
        ext = np.empty(self.n_sub + 1, dtype=np.result_type(per_sub, fill))
        ext[:-1] = per_sub
        ext[-1] = fill
        return ext[self.Gx[rows]]

    def implied(self) -> np.ndarray | None:
        """(goals, slots) bool: the slots whose sub-goal another sub-goal of the same goal implies
        (`planning.cost.implied_slots`: the same ∀ placement with a strict superset of its states), or None when
        no goal has one. Decided once per distinct pair of sub-goals."""
        if not hasattr(self, "_implied"):
            self._implied = None
            keys: dict = {}
            kid = np.array([keys.setdefault((s.subject_type, s.subject, s.relation, s.target, s.target_type),
                                            len(keys)) if s.quantifier == "forall" else -1
                            for s in self.subgoals] or [-1])
            if not keys:  # no ∀ sub-goal
                return None
            # a key only one sub-goal has cannot pair two different sub-goals: it is dropped before the rows
            # are looked at
            counts = np.bincount(kid[kid >= 0], minlength=len(keys))
            kid = np.where((kid >= 0) & (counts[np.maximum(kid, 0)] >= 2), kid, -1)
            if not (kid >= 0).any():
                return None
            K = np.where(self.valid, kid[self.Gc], -1)
            # only the goals with two ∀ slots of one key can have one (most have none): the pairs of slots are
            # looked at on those rows alone
            two = np.flatnonzero((K >= 0).sum(axis=1) >= 2)
            Ks = np.sort(K[two], axis=1)
            some = two[((Ks[:, 1:] == Ks[:, :-1]) & (Ks[:, 1:] >= 0)).any(axis=1)]
            if some.size == 0:
                return None
            K, G = K[some], self.G[some]
            k = K.shape[1]
            sub_mask = np.zeros(G.shape, dtype=bool)
            memo: dict = {}
            for a in range(k):
                for b in range(k):
                    if a == b:
                        continue
                    cand = (K[:, a] == K[:, b]) & (K[:, a] >= 0) & (G[:, a] != G[:, b])
                    if not cand.any():
                        continue
                    rows = np.flatnonzero(cand)
                    pairs = np.stack([G[rows, a], G[rows, b]], axis=1)
                    uniq, inv = np.unique(pairs, axis=0, return_inverse=True)
                    hit = np.array([memo.setdefault((int(x), int(y)), implied_slots(
                        [self.subgoals[int(x)], self.subgoals[int(y)]]) == {1}) for x, y in uniq.tolist()])
                    sub_mask[rows, b] |= hit[inv.reshape(-1)]
            if sub_mask.any():
                mask = np.zeros(self.G.shape, dtype=bool)
                mask[some] = sub_mask
                self._implied = mask
        return self._implied

    def gather(self, per_sub: np.ndarray, fill=0):
        """Per goal and column: the column's sub-goal's value in `per_sub`, `fill` on padding (one look-up into
        `per_sub` with `fill` appended: the same values and dtype as ``np.where(valid, per_sub[Gc], fill)``)."""
        if len(per_sub) != self.n_sub:
            return np.where(self.valid, per_sub[self.Gc], fill)
        ext = np.empty(self.n_sub + 1, dtype=np.result_type(per_sub, fill))
        ext[:-1] = per_sub
        ext[-1] = fill
        return ext[self.Gx]

    def mentioning(self, types, names) -> set[int]:
        """Ids of the sub-goals whose subject or target type is in `types` or whose target is in `names`."""
        out: set[int] = set()
        for t in types:
            out |= self.by_type.get(t, set())
        for x in names:
            out |= self.by_target.get(x, set())
        return out


class SubgoalStates:
    """The distinct sub-goals' cost facts at the states of a trajectory: `costs(k)[sid]` (a `SubgoalCost`) and
    `sat(k)` (bool array over sub-goal ids), built on demand. A state whose cost model inherits from the one
    before (see `CostModel.changes`) takes that state's facts and recomputes only the sub-goals its action
    touches, so a step costs what it changes, not one look-up per sub-goal."""

    def __init__(self, traj: Trajectory, index: GoalIndex):
        self.traj = traj
        self.index = index
        self._costs: dict[int, list] = {}
        self._sat: dict[int, np.ndarray] = {}

    def costs(self, k: int) -> list:
        if k not in self._costs:
            self._build(k)
        return self._costs[k]

    def sat(self, k: int) -> np.ndarray:
        if k not in self._sat:
            self._build(k)
        return self._sat[k]

    def _build(self, k: int) -> None:
        models, subs = self.traj.models, self.index.subgoals
        start = k  # walk back to a state already built, or one that inherits nothing
        while start not in self._costs and start > 0 and models[start].changes is not None:
            start -= 1
        for j in range(start, k + 1):
            if j in self._costs:
                continue
            m = models[j]
            changes = m.changes
            if changes is None or j - 1 not in self._costs:
                costs = [m.subgoal(s) for s in subs]
                sat = np.array([c.satisfied for c in costs] or [True])
            else:
                costs, sat = self._costs[j - 1], self._sat[j - 1]
                touched = self.index.mentioning(*changes)
                if touched:
                    costs, sat = list(costs), sat.copy()
                    for sid in touched:
                        costs[sid] = m.subgoal(subs[sid])
                        sat[sid] = costs[sid].satisfied
            self._costs[j], self._sat[j] = costs, sat


def _floor_log(rows: np.ndarray, values: np.ndarray, n: int, floor: float | None, log_floor=None) -> np.ndarray:
    """A row of per-goal log terms that are `values` (already on the probability or log scale, see below) on
    the goals `rows` and the noise floor elsewhere: `np.log(values)` and `np.log(floor)` when `floor` is given,
    else `values` and `log_floor` as they are. Each element is computed by the same ufunc as on the whole row,
    so the row is the one the whole-row expression gives."""
    if floor is not None:
        log_floor = np.log(np.array([floor]))
        values = np.log(values)
    out = np.full(n, log_floor[0])
    out[rows] = values
    return out


def _weights(unsat: np.ndarray, active: np.ndarray) -> np.ndarray:
    """P(current sub-goal column) per goal: the active column if still unfinished, else uniform over unfinished."""
    n, k = unsat.shape
    rows = np.arange(n)
    act_ok = (active >= 0) & unsat[rows, np.maximum(active, 0)]
    count = unsat.sum(axis=1, keepdims=True)
    w = np.where(count > 0, unsat / np.maximum(count, 1), 0.0)
    onehot = np.zeros((n, k))
    onehot[rows[act_ok], active[act_ok]] = 1.0
    return np.where(act_ok[:, None], onehot, w)


def _remaining_plans(idx: GoalIndex, costs, model: CostModel, unsat: np.ndarray) -> np.ndarray:
    """`CostModel.plan_cost` of every goal at once (the cut-off's remaining plan): the unfinished sub-goals'
    plans, less a sub-goal another one implies, less a tool several sub-goals share counted again, less one
    walk when the human stands where a remaining state is acted on."""
    plan = np.array([c.plan if not c.satisfied else 0 for c in costs] or [0], dtype=np.int64)
    per = np.where(unsat, plan[idx.Gc], 0)
    implied = idx.implied()
    if implied is not None:
        per = np.where(implied, 0, per)
    total = per.sum(axis=1)
    if not idx.stateful:
        return total
    # the tools each unfinished sub-goal with states counts, as ids; a goal pays a shared one once
    tool_ids: dict[str, int] = {}
    tool_cost: list[int] = []
    used: dict[int, list[int]] = {}
    here = np.zeros(len(costs) or 1, dtype=bool)
    at = model.human_at
    # both facts read only the part's states, which many sub-goals share: asked once per distinct states
    tools_of: dict = {}
    here_of: dict = {}
    for sid in idx.stateful:
        c = costs[sid]
        if c.satisfied or not c.states:
            continue
        tools = tools_of.get(c.states)
        if tools is None:
            tools = tools_of[c.states] = model.state_tools_used(c.states)
        for t, tc in tools:
            if t is None:
                continue
            if t not in tool_ids:
                tool_ids[t] = len(tool_cost)
                tool_cost.append(tc)
            used.setdefault(sid, []).append(tool_ids[t])
        if at is not None:
            h = here_of.get(c.states)
            if h is None:
                h = here_of[c.states] = at in model.state_here_places(c)
            here[sid] = h
    if used:
        m = max(len(v) for v in used.values())
        T = np.full((len(costs) or 1, m), -1, dtype=np.int64)
        n_used = np.zeros(len(costs) or 1, dtype=np.int64)
        for sid, v in used.items():
            T[sid, :len(v)] = v
            n_used[sid] = len(v)
        # a tool counted twice needs two tool entries in a goal's unfinished slots: only those goals are sorted
        two = np.flatnonzero(np.where(unsat, n_used[idx.Gc], 0).sum(axis=1) >= 2)
        if two.size:
            G = np.where(unsat[two][:, :, None], T[idx.Gc[two]], -1).reshape(two.size, -1)
            G = np.sort(G, axis=1)
            dup = (G[:, 1:] == G[:, :-1]) & (G[:, 1:] >= 0)
            costs_t = np.array(tool_cost, dtype=np.int64)
            total = total.copy()
            total[two] -= np.where(dup, costs_t[np.maximum(G[:, 1:], 0)], 0).sum(axis=1)
    total = total - (unsat & here[idx.Gc]).any(axis=1)
    return np.maximum(0, total)


def loglik_matrix_fast(goals, traj: Trajectory, cfg: ModelConfig) -> np.ndarray:
    """(n_actions, n_goals) per-action log-likelihood contributions; equal to `loglik_matrix`, vectorised."""
    n = traj.n
    ng = len(goals)
    out = np.zeros((n, ng))
    if ng == 0 or n == 0:
        return out
    idx = GoalIndex(goals, reads=traj.models[0].state_reads)
    subs = idx.subgoals
    states = SubgoalStates(traj, idx)
    eta = cfg.noise
    rows = np.arange(ng)
    active = np.full(ng, -1, dtype=np.int64)
    completed = np.zeros(ng, dtype=bool)
    f_fetch = f_carry = None
    carry_from: dict = {}
    pick_total = np.zeros(ng)
    w_pick = None
    for i, a in enumerate(traj.actions):
        if a.verb == "pick":
            s0 = traj.chunk_start[i]
            m0 = traj.models[s0]
            w0 = traj.states[s0]
            at = w0.human_at
            ff = np.zeros(len(subs))
            fc = np.zeros(len(subs))
            fs = np.zeros(len(subs)) if idx.stateful else None
            costs = states.costs(s0)
            carry_from = {}
            # only sub-goals that mention the object's type or the object can have it as a candidate or target
            # (or, for the sub-goals with states, as a tool or an object to carry to an appliance)
            for sid in sorted(idx.mentioning((w0[a.target].type,), (a.target,))):
                s, c = subs[sid], costs[sid]
                keep, carry = _carry_pick(s, m0, at, a.target, cfg)
                share, sshare = _split(c)
                if a.target in c.candidates:
                    ff[sid] = _choose_next(m0, c, at, cfg)[a.target] * keep * share if c.states else \
                        _choose_next(m0, c, at, cfg)[a.target] * keep
                if carry > 0:
                    fc[sid] = carry
                    carry_from[sid] = (c, m0)
                if sshare > 0:
                    qs = state_pick(c, m0, a.target, at, cfg.beta)
                    if qs > 0:
                        fs[sid] = qs * sshare
                        carry_from[sid] = (c, m0)
            # only the goals with a sub-goal that explains the pick (`picked`) get more than the noise floor
            # here and at the put: the others' terms are all 0, their sums 0, their sub-goal in progress kept
            with_state = fs is not None and fs.any()
            picked = idx.rows_with((ff != 0) | (fc != 0) | ((fs != 0) if with_state else False))
            unsat = idx.valid[picked] & ~idx.gather_rows(states.sat(s0), picked, True)
            w_pick = _weights(unsat, active[picked])
            f_fetch, f_carry = idx.gather_rows(ff, picked), idx.gather_rows(fc, picked)
            f_state = idx.gather_rows(fs, picked) if with_state else None
            pick_total = np.zeros(ng)
            if f_state is None:
                pick_total[picked] = (w_pick * (f_fetch + f_carry)).sum(axis=1)
            else:
                pick_total[picked] = (w_pick * (f_fetch + f_carry + f_state)).sum(axis=1)
            out[i] = _floor_log(picked, (1 - eta) * pick_total[picked] + eta / traj.n_movable, ng,
                                eta / traj.n_movable)
        elif a.verb == "put":
            if w_pick is None:
                continue
            m_b, w_b = traj.models[i], traj.states[i]
            pf = np.zeros(len(subs))  # needed only where the pick had a fetch probability (else jf is 0 anyway)
            for sid in np.flatnonzero(ff):
                pf[sid] = _put_prob(subs[sid], a, w_b, m_b, cfg)
            pc = np.zeros(len(subs))
            is_loc = w_b[a.container].is_location
            for sid, (c0, model0) in carry_from.items():
                if fc[sid] > 0:
                    pc[sid] = _carry_put(c0, model0, a.container, is_loc, cfg)
            jf = w_pick * f_fetch * idx.gather_rows(pf, picked)
            jc = w_pick * f_carry * idx.gather_rows(pc, picked)
            chunk = np.zeros(ng)
            if f_state is None:
                chunk[picked] = (jf + jc).sum(axis=1)
            else:
                ps = np.zeros(len(subs))
                tool_s = np.zeros(len(subs), dtype=bool)
                for sid in np.flatnonzero(fs).tolist():
                    c0, model0 = carry_from[sid]
                    ps[sid] = state_put(c0, model0, a, w_b, cfg.put_slip)
                    tool_s[sid] = a.target in model0.state_tools(c0.states)
                js = w_pick * f_state * idx.gather_rows(ps, picked)
                chunk[picked] = (jf + jc + js).sum(axis=1)
            # off the goals `picked` the chunk and the pick are both at the noise floor
            p_pick = (1 - eta) * pick_total[picked] + eta / traj.n_movable
            on = np.log((1 - eta) * chunk[picked] + eta * traj.noise_chunk()) - np.log(p_pick)
            off = np.log(np.array([eta * traj.noise_chunk()])) - np.log(np.array([eta / traj.n_movable]))
            out[i] = _floor_log(picked, on, ng, None, off)
            # the sub-goal in progress: only the goals `picked` can have one explaining the chunk
            lrows = np.arange(picked.size)
            act = active[picked]
            bf, bc = jf.max(axis=1), jc.max(axis=1)
            jbf, jbc = jf.argmax(axis=1), jc.argmax(axis=1)
            sat_after = idx.gather_rows(states.sat(i + 1), picked, True)
            if f_state is None:
                explained = (1 - eta) * np.maximum(bf, bc) > eta * traj.noise_chunk()
                carry = bc > bf
                done_f = sat_after[lrows, jbf]
                new_active = np.where(carry, jbc, np.where(done_f, -1, jbf))
            else:  # the best kind, in the reference's order on ties: fetch, carry, state
                bs, jbs = js.max(axis=1), js.argmax(axis=1)
                explained = (1 - eta) * np.maximum(np.maximum(bf, bc), bs) > eta * traj.noise_chunk()
                carry = (bc > bf) & (bc >= bs)
                state = (bs > bf) & (bs > bc)
                done_f = sat_after[lrows, jbf]
                done_s = sat_after[lrows, jbs]
                act0 = np.maximum(act, 0)
                # a tool's put keeps an unfinished sub-goal in progress (a state action in the chunk may have set it)
                tool_put = idx.gather_rows(tool_s, picked, False)[lrows, jbs]
                stay = (act >= 0) & ((js[lrows, act0] > 0) | (tool_put & ~sat_after[lrows, act0]))
                tie = ((js >= (bs - TOL)[:, None]) & (js > 0)).sum(axis=1) > 1
                s_new = np.where(stay | done_s, act, np.where(tie, -1, jbs))
                new_active = np.where(carry, jbc, np.where(state, s_new, np.where(done_f, -1, jbf)))
                carry = carry | state
            active = active.copy()
            active[picked] = np.where(explained, new_active, act)
            completed = np.zeros(ng, dtype=bool)
            completed[picked] = explained & ~carry & done_f
            w_pick = None
        elif a.verb == "close":
            costs = states.costs(i)
            ok_s = np.array([s.target_closed and c.target == a.target and not c.needed
                             for s, c in zip(subs, costs)])
            if idx.stateful:
                for sid in idx.stateful:
                    ok_s[sid] = ok_s[sid] or (not costs[sid].satisfied and state_close(costs[sid], a))
            ok = np.zeros(ng, dtype=bool)  # a goal with a sub-goal the close fits
            ok[idx.rows_with(ok_s.astype(bool))] = True
            out[i] = np.log((1 - eta) * ok + eta / traj.n_openable)
        elif a.verb in STATE_EFFECTS:
            q = np.zeros(len(subs))
            if idx.stateful:
                costs, m = states.costs(i), traj.models[i]
                for sid in idx.stateful:
                    if not costs[sid].satisfied:
                        q[sid] = state_act(costs[sid], m, a)
            live = idx.rows_with(q != 0)  # the others' best is 0 and their sub-goal in progress stays
            qg = idx.gather_rows(q, live, 0.0)
            best = np.zeros(ng)
            best[live] = qg.max(axis=1)
            out[i] = np.log((1 - eta) * best + eta / traj.n_state_options)
            completed = np.zeros(ng, dtype=bool)  # as the reference: no stop right after that finishing put
            if idx.stateful:  # as the reference: the explaining sub-goal becomes the one in progress
                lrows, act, bl = np.arange(live.size), active[live], best[live]
                cur = np.where(act >= 0, qg[lrows, np.maximum(act, 0)], -1.0)
                jb = qg.argmax(axis=1)
                tied = (qg >= (bl - TOL)[:, None]).sum(axis=1) > 1
                switch = (bl > 0) & ((act < 0) | (cur < bl - TOL))
                sat1 = idx.gather_rows(states.sat(i + 1), live, True)
                new = np.where(switch, np.where(tied, -1, jb), act)
                done = (new >= 0) & sat1[lrows, np.maximum(new, 0)]
                active = active.copy()
                active[live] = np.where(bl > 0, np.where(done, -1, new), act)
    sat_f = idx.gather(states.sat(n), True)
    unsat_f = idx.valid & ~sat_f
    all_done = ~unsat_f.any(axis=1)
    end = np.zeros(ng)
    k = traj.last_step
    if k < n - 1:
        s0 = k + 1
        m0 = traj.models[s0]
        at = traj.states[s0].human_at
        dest = traj.states[-1].human_at
        tr = np.zeros(len(subs))
        opened = _trailing_opens(traj, s0) if cfg.end_evidence else frozenset()
        for sid, c in enumerate(states.costs(s0)):
            # the sum below is 0 unless some candidate lies where the walk went
            if _has_candidate_at(m0, c, dest):
                soft = _choose_next(m0, c, at, cfg)
                keep = _fetch_share(subs[sid], m0, at, cfg)
                fits = _opens_fit(opened, m0, c, cfg)
                tr[sid] = keep * sum(v for x, v in soft.items() if m0.fetch(x).location == dest and fits(x))
            if c.states:
                share, sshare = _split(c)
                tr[sid] = share * tr[sid] + sshare * state_walk(c, m0, dest)
        live = idx.rows_with(tr != 0)  # the goals whose walk term is not 0
        unsat0 = idx.valid[live] & ~idx.gather_rows(states.sat(s0), live, True)
        p = np.zeros(ng)
        p[live] = (_weights(unsat0, active[live]) * idx.gather_rows(tr, live)).sum(axis=1)
        end += np.log((1 - eta) * p + eta / traj.n_locations)
    else:
        share = (unsat_f & idx.gather(idx.exists, False)).sum(axis=1) / np.maximum(1, unsat_f.sum(axis=1))
        end += np.where(completed, np.log((1 - eta) * share + eta), 0.0)
    if cfg.cutoff:
        remaining = np.minimum(_remaining_plans(idx, states.costs(n), traj.models[-1], unsat_f), 10**4)
        if cfg.walked_rest and k < n - 1:
            dest = traj.states[-1].human_at
            m0 = traj.models[k + 1]
            here = np.array([_has_candidate_at(m0, c, dest) for c in states.costs(k + 1)] or [False])
            walked = (idx.gather(here, False) & unsat_f).any(axis=1)
            remaining = np.maximum(0, remaining - walked)
        uniq, which = np.unique(remaining, return_inverse=True)  # a few distinct plan lengths
        values = [int(r) for r in uniq]
        free = _cutoff_probs(traj, values, cfg)
        p_cut = np.array([free[r] for r in values])[which.reshape(-1)]
        if k < n - 1:
            blocked = _cutoff_probs(traj, values, cfg, blocked=True)
            p_b = np.array([blocked[r] for r in values])[which.reshape(-1)]
            n_forall = (unsat_f & ~idx.gather(idx.exists, False)).sum(axis=1)
            p_all = n_forall / np.maximum(1, unsat_f.sum(axis=1))
            p_cut = np.where(completed, p_all * p_b + (1 - p_all) * p_cut, p_cut)
        end += np.log(p_cut)
    end = np.where(all_done, math.log(cfg.done_floor), end)
    out[n - 1] += end
    return out
