"""P(the human's actions | goal) by replaying the project's own generator exactly (a diagnostic, slow).

The generator's human (`generation/`) draws, for an episode with goal g on the initial world w0:

1. a location order for its heuristic quirks (`relaxed.location_order(w0, g.subgoals, rng)`),
2. an order of g's sub-goals (a uniform permutation, `human_planner.plan_goal`),
3. per sub-goal, a weighted A* plan from the world the previous one left (`human_planner.plan_subgoal`), whose
   ties in f are broken by uniform random keys,
4. the cut-off (`cutoff.cut_off`): a stop step uniform on [⌊(L−4)/2⌋, L−5], then the first empty-handed step
   that is not the first action of a ∀ sub-goal; the attempt is dropped unless ≥ 3 actions are done and ≥ 2
   left (`Cutoff.keep`), or when a sub-goal has no plan (`NoPlan`).

`ExactReplay.likelihood(subgoals)` is P(observed actions, kept | g) under that process:

* location orders: `orders` draws of `location_order` (Monte Carlo; an order matters only through the
  questions the relaxed cost asks it, so A* results are shared between orders that answer them alike:
  `relaxed.TracedOrder`);
* sub-goal orders: all of them, exactly (a recursion over the sub-goals left, each with probability 1/|left|);
* A* ties: `ties` runs of `plan_subgoal` per (world, sub-goal, order class), each with fresh random keys; the
  distinct plans with their frequencies stand for the tie distribution (Monte Carlo; cached per world, so every
  goal that shares a sub-goal from the same world uses the same draws);
* a replay is cut at its first action that differs from the observed ones (the A* of later sub-goals is run
  only on branches that match the observed prefix, or, past it, only for the plan length L the cut-off needs);
* the cut-off is computed exactly: P(done = n | the branch's L and ∀ sub-goal starts).

`sound_candidates` is the pruning rule: a goal is dropped only when an observed pick or put is one the
generator's planner cannot emit for any of its sub-goals (see its docstring), so no goal of non-zero likelihood
is dropped. What the replay does not model: the generator's later filters (a useful object exists, a speakable
meaning, a sub-goal the meant object serves), and the per-template acceptance rates (the template prior stays
uniform, as in `fiser`).
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..actions.human import STATE_EFFECTS
from ..generation.cutoff import MIN_DONE, MIN_LEFT
from ..planning.cost import has_states
from ..generation.human_planner import NoPlan, SubgoalSearch, apply_plan
from ..generation.relaxed import TracedOrder, _first_ranked, location_order

#: "some y" candidate sets up to this size have every ranking enumerated (4! = 24)
MAX_ENUMERATED = 4
NO_PLAN = "no-plan"  # the outcome of an A* run that raised NoPlan (the generator drops the attempt)


@dataclass(frozen=True)
class ReplayConfig:
    orders: int = 256  # location orders drawn per goal (rounded up to a multiple of the enumerated rankings)
    ties: int = 16  # A* runs (tie keys) per (world, sub-goal, order class)
    seed: int = 0


def _compatible(traced: TracedOrder, ranks: dict) -> bool:
    """Would `ranks` make every A* run done under `traced` go the same way? (Each run asks the order only the
    questions `traced` recorded; see `relaxed.TracedOrder`.)"""
    asked = traced._asked  # the questions the relaxed cost asked (generation/relaxed.py)
    if not asked:
        return True  # the runs never read the order
    if ranks.keys() == traced.ranks.keys():
        return traced.agrees(ranks)
    # over another name set only "which of these comes first" questions can be re-asked as they were
    for (kind, names), answer in asked.items():
        if kind != "first" or _first_ranked(ranks, names) != answer:
            return False
    return True


def cutoff_probability(n: int, total: int, last_stop: int) -> float:
    """P(the cut-off rule stops after exactly `n` actions of a plan of length `total`), given that action index
    `n` is a possible stop (empty hand, not the first action of a ∀ sub-goal) and `last_stop` is the last
    possible stop before it (−1: none); 0 when the attempt would be dropped (`Cutoff.keep`)."""
    if n < MIN_DONE or total - n < MIN_LEFT:
        return 0.0
    lo, hi = ((total - 4) // 2, total - 5) if total >= 5 else (0, 0)
    a, b = max(lo, last_stop + 1), min(hi, n)
    return max(0, b - a + 1) / (hi - lo + 1)


def _advance(key, actions):
    """The state key after `actions`: (where the human is, moved objects' containers, open states changed)."""
    at, moved, opened = key
    moved, opened = dict(moved), dict(opened)
    for a in actions:
        if a.verb == "move":
            at = a.target
        elif a.verb == "pick":
            moved[a.target] = None
        elif a.verb == "put":
            moved[a.target] = a.container
        elif a.verb == "open":
            opened[a.target] = True
        elif a.verb == "close":
            opened[a.target] = False
    return (at, frozenset(moved.items()), frozenset(opened.items()))



class Symmetry:
    """Objects the human's planner cannot tell apart on a world: subjects of one type in the same container,
    holding nothing and no receptacle (so no target of any sub-goal). The planner reads of them only their
    type, container and the containers' open states, and A*'s tie keys are i.i.d., so its plan distribution
    is the same under any relabelling of such a group: a plan's probability is its orbit's over the orbit's
    size. Sampling estimates orbits (few) instead of plans (many)."""

    def __init__(self, world, type_: str):
        groups: dict = {}
        for x in world.of_type(type_):
            o = world[x]
            if o.container is None or o.is_receptacle or o.is_location or world.contents(x):
                continue
            groups.setdefault(o.container, []).append(x)
        self.group = {x: tuple(sorted(g)) for g in groups.values() if len(g) > 1 for x in g}

    def canonical(self, actions) -> tuple:
        """The orbit's representative: each group's members renamed, in order of first mention, to the group's
        names in sorted order."""
        if not self.group:
            return tuple(actions)
        ren: dict = {}
        used: dict = {}
        out = []
        for a in actions:
            x = a.target
            g = self.group.get(x)
            if g is not None:
                if x not in ren:
                    k = used.get(g, 0)
                    ren[x] = g[k]
                    used[g] = k + 1
                a = replace(a, target=ren[x])
            out.append(a)
        return tuple(out)

    def _mentioned(self, actions) -> dict:
        out: dict = {}
        for a in actions:
            g = self.group.get(a.target)
            if g is not None:
                out.setdefault(g, [])
                if a.target not in out[g]:
                    out[g].append(a.target)
        return out

    def orbit(self, canon) -> int:
        """How many distinct plans the representative `canon` stands for."""
        size = 1
        for g, xs in self._mentioned(canon).items():
            size *= math.perm(len(g), len(xs))
        return size

    def completions(self, canon, prefix) -> tuple[tuple, int]:
        """A plan of `canon`'s orbit that starts with `prefix` (a plan's first actions whose canonical form is
        canon[:len(prefix)]), and how many plans of the orbit do."""
        if not self.group:
            return canon, 1
        seen = self._mentioned(prefix)
        mention = self._mentioned(canon)
        back: dict = {}
        count = 1
        for g, xs in mention.items():
            actual = seen.get(g, [])
            rest = [y for y in g if y not in actual]
            for i, x in enumerate(xs):
                back[x] = actual[i] if i < len(actual) else rest[i - len(actual)]
            count *= math.perm(len(g) - len(actual), len(xs) - len(actual))
        return tuple(replace(a, target=back.get(a.target, a.target)) for a in canon), count


@dataclass
class ReplayStats:
    astar_runs: int = 0
    astar_cached: int = 0
    walks: int = 0  # walks over sub-goal orders and plans (one per class of location orders)
    walks_shared: int = 0  # location orders that reused a walk (they answer its questions alike)
    tie_classes: list = field(default_factory=list)  # distinct plans per A* distribution


class ExactReplay:
    """The exact-replay likelihood for one trajectory (`inference.likelihood.Trajectory`): call `likelihood`
    for each candidate goal; A* results are shared between goals."""

    def __init__(self, traj, config: ReplayConfig = ReplayConfig()):
        self.traj = traj
        self.cfg = config
        self.w0 = traj.states[0]
        self.obs = tuple(traj.actions)
        self.n = len(self.obs)
        # step t is a possible stop only with an empty hand (before action t)
        self.empty = [traj.states[t].human_holding is None for t in range(self.n + 1)]
        self._plans: dict = {}  # (state key, sub-goal) -> [(TracedOrder, {plan: p})]
        self._runs = 0
        self._used: dict = {}
        self.stats = ReplayStats()

    # -- A* outcome distributions ------------------------------------------------------------------------------
    def plans(self, world, key, sg, ranks: dict):
        """(`Symmetry` of the world for sg's subjects, {orbit representative or NO_PLAN: (P(orbit), orbit
        size)}) of `plan_subgoal(world, sg)` under `ranks`, from `ties` runs with fresh tie keys."""
        entries = self._plans.setdefault((key, sg), [])
        for traced, dist in entries:
            if _compatible(traced, ranks):
                self.stats.astar_cached += 1
                self._used[id(traced)] = traced
                return dist
        traced = TracedOrder(dict(ranks))
        sym = Symmetry(world, sg.subject_type)
        counts: dict = {}
        m = self.cfg.ties
        try:
            search = SubgoalSearch(world, sg, order=traced)  # h and successors shared by the m runs
        except NoPlan:
            search = None
        for _ in range(m):
            rng = np.random.default_rng([self.cfg.seed, self._runs])
            self._runs += 1
            try:
                if search is None:
                    raise NoPlan(str(sg))
                out = sym.canonical(search.plan(rng))
            except NoPlan:
                out = NO_PLAN
            counts[out] = counts.get(out, 0) + 1
        dist = (sym, {p: (c / m, 1 if p is NO_PLAN else sym.orbit(p)) for p, c in counts.items()})
        entries.append((traced, dist))
        self._used[id(traced)] = traced
        self.stats.astar_runs += m
        self.stats.tie_classes.append(len(counts))
        return dist

    # -- the walk ------------------------------------------------------------------------------------------
    def likelihood(self, subgoals) -> float:
        """P(the observed actions, and the attempt kept | goal `subgoals`) under the generator's human."""
        subgoals = tuple(subgoals)
        rng = np.random.default_rng([self.cfg.seed, 1 + _stable_hash(subgoals)])
        key0 = (self.w0.human_at, frozenset(), frozenset())
        total = 0.0
        walks: list = []  # (the A* distributions a walk used, its value): an order they all agree with walks alike
        # `location_order` ranks the locations and, apart, the "some y" candidates, each uniformly: the
        # candidates' ranks (at most a few objects) are enumerated exactly, the locations' drawn
        cands = sorted({t for sg in subgoals if sg.target is None for t in sg.candidate_targets(self.w0)})
        perms = list(itertools.permutations(range(len(cands)))) if len(cands) <= MAX_ENUMERATED else [None]
        draws = -(-self.cfg.orders // len(perms)) * len(perms)
        for r in range(draws):
            ranks = location_order(self.w0, subgoals, rng)
            if perms[0] is not None:
                ranks.update(zip(cands, perms[r % len(perms)]))
            for used, value in walks:
                if all(_compatible(t, ranks) for t in used):
                    self.stats.walks_shared += 1
                    break
            else:
                self._used = {}
                value = self._observed(subgoals, ranks, {}, self.w0, key0, 0, frozenset(range(len(subgoals))), ())
                walks.append((list(self._used.values()), value))
                self.stats.walks += 1
            total += value
        return total / draws

    def _last_stop(self, starts) -> int:
        for t in range(self.n - 1, -1, -1):
            if self.empty[t] and t not in starts:
                return t
        return -1

    def _observed(self, subgoals, ranks, memo, world, key, c: int, left: frozenset, starts: tuple) -> float:
        """Probability mass of the branches that reproduce the observed actions from index `c` (a sub-goal
        boundary, world `world`) with the sub-goals `left` still to plan; `starts`: the indices where a ∀
        sub-goal's first action fell so far."""
        n = self.n
        if c == n:  # the prefix ends at a sub-goal boundary: action n is the next sub-goal's first
            out = 0.0
            last = self._last_stop(starts)
            for (rest, first_forall), p in self._rest(subgoals, ranks, memo, world, key, left).items():
                if rest and not first_forall and self.empty[n]:
                    out += p * cutoff_probability(n, n + rest, last)
            return out
        if not left:
            return 0.0  # the goal was reached before the observed actions end
        out = 0.0
        share = 1.0 / len(left)
        for j in sorted(left):
            sg = subgoals[j]
            sym, dist = self.plans(world, key, sg, ranks)
            for canon, (p, orbit) in dist.items():
                if canon is NO_PLAN:
                    continue
                m = len(canon)
                if m == 0:
                    out += share * p * self._observed(subgoals, ranks, memo, world, key, c, left - {j}, starts)
                    continue
                k = min(m, n - c)
                seen = self.obs[c:c + k]
                if sym.canonical(seen) != canon[:k]:
                    continue  # no plan of this orbit does what the human did
                st = starts + (c,) if sg.quantifier == "forall" else starts
                if c + m <= n:  # the observed plan itself, one of its orbit's `orbit` plans
                    out += share * p / orbit * self._observed(subgoals, ranks, memo, self.traj.states[c + m],
                                                              _advance(key, seen), c + m, left - {j}, st)
                    continue
                # the observed actions end inside this plan: action n is a possible stop iff the hand is empty
                if not self.empty[n]:
                    continue
                plan, count = sym.completions(canon, seen)  # the rest is the same for each (symmetry)
                last = self._last_stop(st)
                after = apply_plan(world, plan)
                for (rest, _), q in self._rest(subgoals, ranks, memo, after, _advance(key, plan),
                                               left - {j}).items():
                    out += share * p * count / orbit * q * cutoff_probability(n, c + m + rest, last)
        return out

    def _rest(self, subgoals, ranks, memo, world, key, left: frozenset) -> dict:
        """{(length of the rest of the plan, whether its first action starts a ∀ sub-goal): probability} for
        the sub-goals `left` planned from `world` in a random order (mass lost to NoPlan is dropped)."""
        mk = (key, left)
        if mk in memo:
            return memo[mk]
        if not left:
            memo[mk] = {(0, False): 1.0}
            return memo[mk]
        out: dict = {}
        share = 1.0 / len(left)
        for j in sorted(left):
            sg = subgoals[j]
            for plan, (p, _) in self.plans(world, key, sg, ranks)[1].items():
                if plan is NO_PLAN:
                    continue  # a representative stands for its whole orbit: the rest is the same for each
                after = apply_plan(world, plan) if plan else world
                key2 = _advance(key, plan) if plan else key
                for (rest, ff), q in self._rest(subgoals, ranks, memo, after, key2, left - {j}).items():
                    k2 = (len(plan) + rest, (sg.quantifier == "forall") if plan else ff)
                    out[k2] = out.get(k2, 0.0) + share * p * q
        memo[mk] = out
        return out


def _stable_hash(subgoals) -> int:
    """A per-goal seed that does not depend on Python's per-process string hashing."""
    import hashlib
    text = "|".join(f"{s.quantifier},{s.subject_type},{s.relation},{s.target},{s.target_type},{s.target_closed}"
                    for s in sorted(subgoals, key=repr))
    return int.from_bytes(hashlib.blake2b(text.encode(), digest_size=4).digest(), "little")


def sound_candidates(goals, traj) -> list[int]:
    """Indices of the goals the generator's human could have produced the observed actions for.

    The planner (`human_planner._Problem.successors`) picks only a sub-goal's subjects or one of its movable
    target candidates; puts a subject only into one of its sub-goal's targets, a carried target receptacle only
    onto the location where the human stands; opens only a container that holds a subject, or the location it
    rests at, or a target candidate or its location, or (carrying a target receptacle) the location where it
    stands; moves only to where a subject or a target candidate is (or, carrying, where a subject is). (Its only
    other action, `put_down` at the start of a sub-goal, needs a full hand there: a sub-goal's plan never ends
    holding something, since its goal test h = 0 fails while the human holds a subject or a target receptacle,
    and the human starts empty-handed.) A goal for which some observed action fits none of its sub-goals in
    the world where it was done has likelihood zero."""
    w0 = traj.states[0]
    steps = list(zip(traj.actions, traj.states))
    # per world and type: where its objects are (their containers and the locations those rest at)
    places: dict = {}

    def around(w, names):
        out = set()
        for x in names:
            c = w[x].container
            while c is not None:
                out.add(c)
                c = w[c].container
        return out

    def where_type(i, w, type_):
        k = (i, "t", type_)
        if k not in places:
            places[k] = around(w, w.of_type(type_))
        return places[k]

    def where_targets(i, w, sg, ts):
        k = (i, "g", sg)
        if k not in places:
            places[k] = set(ts) | around(w, ts)
        return places[k]

    out = []
    for gi, g in enumerate(goals):
        subs = g.subgoals
        targets = [set(s.candidate_targets(w0)) for s in subs]
        ok = True
        for i, (a, w) in enumerate(steps):
            x = a.target
            if a.verb == "pick":
                tx = w0[x].type
                ok = any(s.subject_type == tx or x in ts for s, ts in zip(subs, targets))
            elif a.verb == "put":
                tx = w0[x].type
                c = a.container
                ok = any((s.subject_type == tx and c in ts) or (x in ts and w0[c].is_location and c == a.location)
                         for s, ts in zip(subs, targets))
            elif a.verb in ("open", "move"):
                held = w.human_holding
                ok = any(x in where_type(i, w, s.subject_type) or x in where_targets(i, w, s, ts)
                         or (held is not None and held in ts and (a.verb == "move" or x == a.location))
                         for s, ts in zip(subs, targets))
            if not ok:
                break
        if ok:
            out.append(gi)
    return out


@dataclass
class ExactPosterior:
    probs: np.ndarray  # over all goals (zero off the candidates)
    likelihood: np.ndarray  # exact likelihood of the replayed candidates (0 for every other goal)
    candidates: list[int]
    dropped_mass: float  # the fast posterior's mass on sound candidates that were not replayed (cap)
    fallback: bool  # every candidate had zero likelihood: the fast posterior is kept
    stats: ReplayStats


def replayable(traj, subgoals) -> bool:
    """Can the exact replay score this trajectory and goal? Only pick-and-place: no state action among the
    human's actions (toggle, heat, cool, slice, soak, clean) and no sub-goal beyond v2's shapes."""
    return not any(a.verb in STATE_EFFECTS for a in traj.actions) and not any(has_states(s) for s in subgoals)


def exact_posterior(post, config: ReplayConfig = ReplayConfig(), max_goals: int | None = None) -> ExactPosterior:
    """The posterior with `post`'s prior (and goals) and the exact-replay likelihood. `post`: a fast
    `GoalPosterior` (its trajectory and prior are used; its probabilities only to order the candidates when more
    than `max_goals` pass the sound rule, and as the fallback when none can be replayed)."""
    traj = post.trajectory
    rep = ExactReplay(traj, config)
    if not replayable(traj, ()):  # state actions: the project's generator never makes them
        return ExactPosterior(np.asarray(post.probs, dtype=np.float64), np.zeros(len(post.goals)), [], 0.0, True,
                              rep.stats)
    cands = sound_candidates(post.goals, traj)
    dropped = 0.0
    if max_goals is not None and len(cands) > max_goals:
        cands = sorted(cands, key=lambda i: (-float(post.probs[i]), i))
        dropped = float(np.sum(post.probs[cands[max_goals:]]))
        cands = sorted(cands[:max_goals])
    if not all(replayable(traj, post.goals[i].subgoals) for i in cands):
        # a goal with states (or a concrete subject, a target per subject) is beyond the generator this replay
        # runs; giving it likelihood 0 would be wrong evidence, so the fast posterior is kept
        return ExactPosterior(np.asarray(post.probs, dtype=np.float64), np.zeros(len(post.goals)), cands, dropped,
                              True, rep.stats)
    lik = np.zeros(len(post.goals))  # 0 off the candidates (the sound rule, or not replayed beyond the cap)
    for i in cands:
        lik[i] = rep.likelihood(post.goals[i].subgoals)
    prior = np.exp(np.asarray(post.log_prior, dtype=np.float64))
    w = lik * prior
    if not w.sum() > 0:
        return ExactPosterior(np.asarray(post.probs, dtype=np.float64), lik, cands, dropped, True, rep.stats)
    return ExactPosterior(w / w.sum(), lik, cands, dropped, False, rep.stats)
