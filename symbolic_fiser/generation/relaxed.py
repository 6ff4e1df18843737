"""An h_FF-like cost of the rest of a pick-and-place goal (the human's relaxed plan length).

In the delete relaxation of the human's domain a fact once true stays true: the human can be at every location it
has moved to, hold every object it has picked, and a container once opened stays open. A relaxed plan for a set
of pick-and-place sub-goals therefore needs: one pick per object to move (unless already held), one put per
(object, target), one move per location that must be visited (other than where the human stands), one open per
closed container that must be passed, one put-down for a needed receptacle the human holds, and one close for a
target that must end closed but is open now. Sub-goals share moves, opens and picks. For a target "some y of type
B" the cheapest y is taken (greedily, given what earlier sub-goals already need); for "exists x" the cheapest x.
This is what FF's relaxed-plan extraction counts on this domain; the count is an integer like the benchmark's.
"""
from __future__ import annotations

from ..logic.subgoal import Subgoal
from ..world import World


class WorldView:
    """Read access the relaxed cost needs, over a plain World."""

    __slots__ = ("world", "at", "holding")

    def __init__(self, world: World, at: str | None = None, holding: str | None = ...):  # type: ignore[assignment]
        self.world = world
        self.at = world.human_at if at is None else at
        self.holding = world.human_holding if holding is ... else holding

    def container(self, name: str) -> str | None:
        return self.world[name].container

    def is_open(self, name: str) -> bool:
        return self.world[name].is_open

    def subjects(self, type_: str) -> list[str]:
        return self.world.of_type(type_)

    def candidates(self, sg: Subgoal) -> list[str]:
        return sg.candidate_targets(self.world)


def _needs_open(view, world: World, c: str) -> bool:
    o = world[c]
    return o.child_relation == "inside" and "openable" in o.abilities and not view.is_open(c)


def _access(view, world: World, c: str, locs: set, opens: set, downs: set) -> None:
    """What reaching into/onto container `c` needs (to pick from it or put into it)."""
    o = world[c]
    if _needs_open(view, world, c):
        opens.add(c)
    if o.is_location:
        locs.add(c)
        return
    where = view.container(c)
    if where is None:  # the receptacle is in the human's hand: put it down first (where the human stands)
        downs.add(c)
        return
    locs.add(where)
    if _needs_open(view, world, where):
        opens.add(where)


def _part(view, world: World, sg: Subgoal, t: str, subjects: list[str], order=None):
    """(picks, puts, locs, opens, downs, closes) for `sg` with target `t`; None if already satisfied with t."""
    placed = [view.container(x) == t for x in subjects]
    closes = 1 if sg.target_closed and view.is_open(t) else 0
    if sg.quantifier == "exists":
        if any(placed):
            return None if not closes else (set(), 0, {_loc(view, world, t)}, set(), set(), closes)
        options = [_part(view, world, Subgoal("forall", x, sg.relation, t, sg.target_type, sg.target_closed), t, [x],
                         order) for x in subjects]
        options = [o for o in options if o is not None]
        if not options:
            return None
        return min(options, key=_size)
    pending = [x for x, ok in zip(subjects, placed) if not ok]
    if not pending and not closes:
        return None
    picks: set = set()
    locs: set = set()
    opens: set = set()
    downs: set = set()
    far = False
    for x in pending:
        c = view.container(x)
        if c is not None:
            picks.add(x)
            _access(view, world, c, locs, opens, downs)
            far = far or _loc(view, world, c) != view.at
    _access(view, world, t, locs, opens, downs)
    puts = len(pending)
    if order is not None and far:
        carry = _carry_tie(view, world, t, order)
        if carry is not None:  # the benchmark's relaxed plan carries the target to `carry` first
            picks.add(t)
            puts += 1
            locs.add(carry)
    return picks, puts, locs, opens, downs, closes


def _carry_tie(view, world: World, t: str, order) -> str | None:
    """The benchmark's FF quirk. With the hand empty and standing where a movable target receptacle rests, "put
    x into t" is reachable at the same planning-graph level directly and after carrying t to any location; the
    relaxed plan takes the achiever that comes first in the operator order, i.e. the location first in the
    episode's (arbitrary) location order. Returns that location when it is not where t is, else None."""
    o = world[t]
    if o.is_location or view.holding is not None:
        return None
    lt = view.container(t)
    if lt is None or lt != view.at or not world[lt].is_location:
        return None
    if _needs_open(view, world, lt):
        return None
    ranks = order.ranks if isinstance(order, TracedOrder) else order
    eligible = [loc for loc in ranks if world[loc].is_location
                and not (world[loc].child_relation == "inside" and _needs_open(view, world, loc))]
    best = order.first_of(eligible) if isinstance(order, TracedOrder) else _first_ranked(order, eligible)
    return None if best is None or best == lt else best


def _first_ranked(order: dict, names) -> str | None:
    """The first of `names` by rank in `order` (names it does not rank come last; ties: the order of `names`)."""
    return min(names, key=lambda t: order.get(t, len(order)), default=None)


class TracedOrder:
    """A location order (name -> rank) that records the questions `relaxed_cost` asks it, so that a computation
    done under it can be reused for another order that answers every one of them the same way.

    The relaxed cost depends on the order only through two questions: which of these tied "some y" candidates
    comes first (`first`), and which of the order's eligible locations comes first (`first_of`, the carry tie;
    the eligible ones are the order's locations that pass a test of the world alone). `agrees(other)` re-asks
    every recorded question of another order over the same names."""

    def __init__(self, ranks: dict):
        self.ranks = ranks
        self._asked: dict[tuple, str | None] = {}

    def first(self, names) -> str | None:
        key = ("first", tuple(names))
        if key not in self._asked:
            self._asked[key] = _first_ranked(self.ranks, key[1])
        return self._asked[key]

    def first_of(self, eligible) -> str | None:
        """`eligible`: some of the order's own names, in its iteration order (as `_carry_tie` lists them)."""
        key = ("of", frozenset(eligible))
        if key not in self._asked:
            self._asked[key] = _first_ranked(self.ranks, eligible)
        return self._asked[key]

    def agrees(self, ranks: dict) -> bool:
        """Would `ranks` answer every question asked so far as this order did?"""
        if ranks.keys() != self.ranks.keys():
            return False
        for (kind, names), answer in self._asked.items():
            if kind == "first":
                again = _first_ranked(ranks, names)
            else:
                again = _first_ranked(ranks, [n for n in ranks if n in names])
            if again != answer:
                return False
        return True


class HandoverMemo:
    """Sub-goal parts shared by the hand-over worlds of one world (`generation.useful.usefulness` scores every
    relevant object x by the relaxed cost of the world in which the human holds x).

    Handing x over changes x's container (it goes to the hand) and what the human holds, nothing else. The part
    of a sub-goal for a target t (`_part`, `_branch_level`) reads the containers of the sub-goal's subjects, of
    their containers and of t, open states, where the human stands, and, only through "the hand is empty",
    the holding and the order (the carry tie needs an empty hand). So it is the same in the hand-over world of
    every x outside those objects: computed once per (sub-goal, target), whatever the goal or the order."""

    def __init__(self, world: World):
        self.world = world
        self._handed: dict[str, World] = {}
        self._relevant: dict[tuple, tuple[set[str], set[str]]] = {}
        self._reads: dict[tuple, frozenset[str]] = {}
        self._parts: dict[tuple, object] = {}
        self._levels: dict[tuple, int] = {}

    def relevant(self, subgoals) -> tuple[set[str], set[str]]:
        """`generation.useful.relevant_objects` on this world, once per goal (callers only read the sets)."""
        key = tuple(subgoals)
        out = self._relevant.get(key)
        if out is None:
            from .useful import relevant_objects  # useful.py imports this module
            out = self._relevant[key] = relevant_objects(self.world, key)
        return out

    def handed_over(self, name: str) -> World:
        """The world after the robot gives `name` to the (empty-handed) human."""
        w = self._handed.get(name)
        if w is None:
            base = self.world
            w = self._handed[name] = base.with_object(base[name].placed(None, None)).with_human(holding=name)
        return w

    def _shared(self, view, sg: Subgoal, t: str, subjects) -> tuple | None:
        """The cache key when `view` shows the hand-over world of an object the part does not read, else None."""
        held = view.holding
        if held is None or self._handed.get(held) is not getattr(view, "world", None) \
                or view.at != self.world.human_at:
            return None
        key = (sg, t)
        reads = self._reads.get(key)
        if reads is None:
            w = self.world
            reads = {t, *subjects}
            reads.update(w[x].container for x in subjects)
            reads.discard(None)
            reads = self._reads[key] = frozenset(reads)
        return None if held in reads else key

    def part(self, view, world: World, sg: Subgoal, t: str, subjects, order=None):
        key = self._shared(view, sg, t, subjects)
        if key is None:
            return _part(view, world, sg, t, subjects, order)
        if key not in self._parts:
            self._parts[key] = _part(view, world, sg, t, subjects, order)
        return self._parts[key]

    def level(self, view, world: World, sg: Subgoal, t: str, subjects) -> int:
        key = self._shared(view, sg, t, subjects)
        if key is None:
            return _branch_level(view, world, sg, t, subjects)
        if key not in self._levels:
            self._levels[key] = _branch_level(view, world, sg, t, subjects)
        return self._levels[key]


def _loc(view, world: World, c: str) -> str | None:
    return c if world[c].is_location else view.container(c)


def _size(part) -> int:
    picks, puts, locs, opens, downs, closes = part
    return len(picks) + puts + len(locs) + len(opens) + len(downs) + closes


def relaxed_cost(view, world: World, subgoals, order=None, memo: "HandoverMemo | None" = None) -> int:
    """The relaxed plan length for all of `subgoals` from the state `view` shows (0 when all are satisfied).
    `order` (location -> rank), if given, turns on the benchmark's operator-order quirks (see `_carry_tie`).
    `memo`: when `view` shows one of a world's hand-over worlds, the sub-goal parts it shares with the others."""
    part_of = memo.part if memo is not None else _part
    at = view.at
    picks: set = set()
    locs: set = set()
    opens: set = set()
    downs: set = set()
    puts = 0
    closes = 0
    for sg in subgoals:
        subjects = view.subjects(sg.subject_type)
        best = None
        best_cost = None
        cands = view.candidates(sg)
        if order is not None and sg.target is None and len(cands) > 1:
            cands = [_first_branch(view, world, sg, cands, subjects, order, memo)]
        for t in cands:
            part = part_of(view, world, sg, t, subjects, order)
            if part is None:
                best = None
                best_cost = 0
                break
            p, n, l, o, d, c = part
            marginal = (len(p - picks) + n + len((l | locs) - {at}) - len(locs - {at}) + len(o - opens)
                        + len(d - downs) + c)
            if best_cost is None or marginal < best_cost:
                best, best_cost = part, marginal
        if best is None:
            continue
        p, n, l, o, d, c = best
        picks |= p
        locs |= l
        opens |= o
        downs |= d
        puts += n
        closes += c
    # The human holds something and must pick something else: a put frees the hand first. That put is already
    # counted when the held object goes into a target the human can reach right now; otherwise it is one more.
    held = view.holding
    if held is not None and picks and held not in picks and not _puts_in_place(view, world, subgoals, held, order):
        puts += 1
    return len(picks) + puts + len(locs - {at}) + len(opens) + len(downs) + closes


def _puts_in_place(view, world: World, subgoals, held: str, order=None) -> bool:
    """Can the held object be put into one of its targets without moving or opening anything? (With the
    benchmark's quirks: only a location target counts; for a receptacle target, "put it on the location here"
    comes first in the operator order and is the relaxed plan's way to free the hand.)"""
    htype = world[held].type
    for sg in subgoals:
        if sg.subject_type != htype:
            continue
        for t in view.candidates(sg):
            if order is not None and not world[t].is_location:
                continue
            if _loc(view, world, t) == view.at and not _needs_open(view, world, t):
                where = view.container(t) if not world[t].is_location else None
                if where is None or not _needs_open(view, world, where):
                    return True
    return False


def _first_branch(view, world: World, sg: Subgoal, cands, subjects, order, memo=None) -> str:
    """The benchmark's FF reads "some y of type B" as a disjunction over the y's and extracts the relaxed plan of
    one branch that holds at the earliest planning-graph level: the first such y in (arbitrary) object order,
    not the cheapest one."""
    level_of = memo.level if memo is not None else _branch_level
    levels = {t: level_of(view, world, sg, t, subjects) for t in cands}
    low = min(levels.values())
    tied = [t for t in cands if levels[t] == low]
    return order.first(tied) if isinstance(order, TracedOrder) else _first_ranked(order, tied)


def _branch_level(view, world: World, sg: Subgoal, t: str, subjects) -> int:
    at = view.at
    he = 0 if view.holding is None else 1

    def at_lvl(loc):
        return 0 if loc == at else 1

    def open_lvl(c, loc):  # level at which container c (resting at loc) is open
        if not _needs_open(view, world, c):
            return 0
        base = at_lvl(loc)
        if loc != c and _needs_open(view, world, loc):
            base = max(base, at_lvl(loc) + 1)
        return base + 1

    def access_lvl(c):  # level at which things in/on c can be reached
        loc = _loc(view, world, c)
        if loc is None:
            return 2  # in the hand: put it down first
        lv = max(at_lvl(loc), open_lvl(c, loc))
        if loc != c:
            lv = max(lv, open_lvl(loc, loc))
        return lv

    target_lvl = access_lvl(t)
    worst = 0
    for x in subjects:
        c = view.container(x)
        if c == t:
            continue
        hold = 0 if c is None else max(access_lvl(c), he) + 1
        worst = max(worst, max(hold, target_lvl) + 1)
        if sg.quantifier == "exists":
            break
    if sg.target_closed and view.is_open(t):
        worst = max(worst, target_lvl + 1)
    return worst


def relevant_locations(world: World, subgoals) -> list[str]:
    """The locations the benchmark's relevance analysis keeps for a goal: where objects of the subjects'
    subclasses and the targets rest, the location targets, and the floor."""
    out = {"floor"}
    for sg in subgoals:
        subj = world.of_type(sg.subject_type)
        names = list(world.of_subclass(world[subj[0]].subclass)) if subj else []
        names += [t for t in sg.candidate_targets(world)]
        for n in names:
            loc = world.location_of(n)
            if loc is not None:
                out.add(loc)
    return sorted(out)


def location_order(world: World, subgoals, rng=None, key: int | None = None) -> dict[str, int]:
    """An order of the goal's relevant locations and of its existential target candidates (the benchmark's
    operator and grounding orders are a set's order): name -> rank. Random from `rng`; or, with `key`, fixed for
    a whole run: each name ranked by a hash keyed by `key`, as a set of strings iterates in one process of the
    benchmark's generator (its string hashing is seeded once per process), so every episode of the run shares
    the same relative order of any two names."""
    if key is not None:
        import hashlib

        def rank(names):
            h = {n: hashlib.blake2b(f"{key}:{n}".encode(), digest_size=8).digest() for n in names}
            return {n: r for r, n in enumerate(sorted(names, key=h.__getitem__))}
    else:
        def rank(names):
            return {names[i]: r for r, i in enumerate(rng.permutation(len(names)))}

    out = rank(relevant_locations(world, subgoals))
    out.update(rank(sorted({t for sg in subgoals if sg.target is None for t in sg.candidate_targets(world)})))
    return out
