"""The h_FF of planning/human_strips.py as it was before its graph was shared between operator orders (session
10): one search per call over the domain's operators in their order. The equivalence tests hold the fast `ff`
to this reference."""
from __future__ import annotations

from symbolic_fiser.planning.human_strips import INF


class ReferenceFF:
    """`ff` of a `HumanDomain` (its operators in its order, its rank, world and branch), computed the old way."""

    def __init__(self, domain):
        self.ops = domain.ops
        self.rank = domain.rank
        self.world = domain.world
        self.branch = domain.branch
        self.satisfied = domain.satisfied

    def _index(self):
        """Integer ids of facts, per operator its precondition and add ids, per fact the operators it enables."""
        fid: dict = {}

        def ids(facts):
            return tuple(fid.setdefault(f, len(fid)) for f in sorted(facts, key=repr))

        self._op_pre = [ids(op.pre) for op in self.ops]
        self._op_add = [ids(op.add) for op in self.ops]
        self._fid = fid
        self._enables: list[list[int]] = [[] for _ in range(len(fid))]
        for i, pre in enumerate(self._op_pre):
            for f in pre:
                self._enables[f].append(i)
        self._pre_len = [len(p) for p in self._op_pre]

    def ff(self, state: frozenset, clauses) -> int:
        """FF's relaxed plan length for the clauses from `state` (INF if the relaxation cannot reach them).

        The planning graph grows until every clause has a reached alternative (level L). With ``branch="earliest"``
        each clause's plan is that of its alternative reached first. With ``branch="final"``, as the benchmark's
        ``StripsHFFHeuristic``, the goal is read only at level L: a clause takes one of its alternatives true at L,
        even when another was true earlier (an exists clause already met in `state` may still send the plan after
        another object). Which one: for a clause of single changeable facts (the benchmark's simple disjunction,
        ``next(iter(intersection))``, a string set's order in its process) the first by `_fact_rank`; otherwise
        (a disjunction of conjunctions) the first in the clause's order."""
        if self.satisfied(state, clauses):
            return 0
        if not hasattr(self, "_fid"):
            self._index()
        fid = self._fid
        n = len(fid)
        alts = []  # per alternative: (clause index, fact ids); facts the operators never add nor hold: unreachable
        for ci, c in enumerate(clauses):
            for a in c:
                ids = []
                ok = True
                for f in a:
                    i = fid.get(f)
                    if i is None:
                        if f not in state:
                            ok = False
                            break
                        continue
                    ids.append(i)
                if ok:
                    alts.append((ci, ids))
        level = [-1] * n
        missing = [len(ids) for _, ids in alts]
        alts_of: dict[int, list[int]] = {}
        for k, (_, ids) in enumerate(alts):
            for i in ids:
                alts_of.setdefault(i, []).append(k)
        open_clauses = len(clauses)
        clause_done = [False] * len(clauses)
        chosen: list[int | None] = [None] * len(clauses)
        unmet = list(self._pre_len)
        enables = self._enables
        ready: list[int] = []
        new = [fid[f] for f in state if f in fid]
        for k, (ci, ids) in enumerate(alts):
            if missing[k] == 0 and not clause_done[ci]:
                clause_done[ci] = True
                chosen[ci] = k
                open_clauses -= 1
        achiever = [-1] * n
        k_level = 0
        op_add = self._op_add
        while True:
            for f in new:
                if level[f] >= 0:
                    continue
                level[f] = k_level
                for j in enables[f]:
                    unmet[j] -= 1
                    if unmet[j] == 0:
                        ready.append(j)
                for a in alts_of.get(f, ()):
                    missing[a] -= 1
                    if missing[a] == 0:
                        ci = alts[a][0]
                        if not clause_done[ci]:
                            clause_done[ci] = True
                            chosen[ci] = a
                            open_clauses -= 1
            if open_clauses == 0:
                break
            if not ready:
                return INF
            nxt = []
            for j in sorted(ready):
                for f in op_add[j]:
                    if level[f] < 0 and achiever[f] < 0:
                        achiever[f] = j
                        nxt.append(f)
            ready = []
            new = nxt
            k_level += 1
        if self.branch == "final":
            chosen = self._final_branches(clauses, alts, missing)
        goals: dict[int, set] = {}
        for a in chosen:
            for f in alts[a][1]:
                goals.setdefault(level[f], set()).add(f)
        plan: set[int] = set()
        true_at: set = set()
        op_pre = self._op_pre
        for lv in range(max(goals, default=0), 0, -1):
            for f in goals.get(lv, ()):
                if (f, lv) in true_at:
                    continue
                j = achiever[f]
                plan.add(j)
                for p in op_pre[j]:
                    pl = level[p]
                    if pl > 0:
                        goals.setdefault(pl, set()).add(p)
                for e in op_add[j]:
                    true_at.add((e, lv))
                    true_at.add((e, lv - 1))
        return len(plan)

    def _fact_rank(self, fid_of: int) -> tuple:
        """A fact's place in the order a set of the benchmark's proposition strings iterates in: the episode's
        `rank` of the objects it names (default: the world's order), then the fact's text."""
        f = self._facts[fid_of]
        names = [x for x in f[1:] if isinstance(x, str) and x in self.world]
        order = self.rank if self.rank is not None else self._world_rank
        return tuple(order.get(n, len(order)) for n in names) + (repr(f),)

    def _final_branches(self, clauses, alts, missing) -> list[int]:
        """Per clause, the alternative (index into `alts`) the benchmark's FF extracts at the last level: among
        the clause's alternatives reached by then, the first by `_fact_rank` when each is a single changeable
        fact, else the first in the clause's order."""
        if not hasattr(self, "_facts"):
            self._facts = {i: f for f, i in self._fid.items()}
            self._world_rank = {o.name: i for i, o in enumerate(self.world)}
        per: list[list[int]] = [[] for _ in clauses]
        for k, (ci, _) in enumerate(alts):
            if missing[k] == 0:
                per[ci].append(k)
        out = []
        for ks in per:
            true = [k for k in ks if not alts[k][1]]  # met by facts no operator changes: the clause is true
            if true:
                out.append(true[0])
            elif all(len(alts[k][1]) == 1 for k in ks):
                out.append(min(ks, key=lambda k: self._fact_rank(alts[k][1][0])))
            else:
                out.append(ks[0])
        return out

