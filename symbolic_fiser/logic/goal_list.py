"""Grounded goals kept as arrays and made only when asked for: a scene grounds up to ~200,000 goals (goal 0's
concrete fillings alone 12,000-86,000), and plan recognition needs, for all of them, only their template and
the ids of their sub-goals; the `GroundedGoal` objects (with their key strings) are made for the few goals a
caller looks at.

* `GoalBlock`: one template's goals as rows: the value each slot took (codes into `values`) and the sub-goal
  each of the template's sub-goals became (ids into `subgoals`, (sub-goal, key) pairs).
* `GoalList`: a sequence of goals made of plain lists of `GroundedGoal`s and blocks, in order: `goals[i]` is the
  same `GroundedGoal` as the eager grounding's (made once, then kept, so its identity is stable); `template_ids`,
  `flat_subgoals` and `key_ranks` answer for every goal without making any.
"""
from __future__ import annotations

import re
from typing import Sequence

import numpy as np


class GoalBlock:
    """One template's goals, as arrays (see the module's docstring)."""

    def __init__(self, template_id: int, name: str, labels: tuple, values: tuple, V: np.ndarray,
                 subgoals: tuple, P: np.ndarray):
        self.template_id = template_id
        self.name = name
        self.labels = labels
        self.values = values
        self.V = V  # (goals, slots): value codes
        self.subgoals = subgoals  # (Subgoal, key) per sub-goal id
        self.P = P  # (goals, the template's sub-goals): sub-goal ids, in the template's order

    @classmethod
    def empty(cls, template, labels: tuple) -> "GoalBlock":
        return cls(template.id, template.name, labels, (), np.zeros((0, len(labels)), dtype=np.int64), (),
                   np.zeros((0, 0), dtype=np.int64))

    def __len__(self) -> int:
        return int(self.V.shape[0])

    def key(self, r: int) -> str:
        sg = self.subgoals
        return f"{self.template_id}: " + " & ".join(sorted([sg[j][1] for j in self.P[r].tolist()]))

    def goal(self, r: int):
        """The `GroundedGoal` of row r (as `grounding_general.ground_general` makes it)."""
        from .grounding import _make_goal
        sg, vals = self.subgoals, self.values
        ids = self.P[r].tolist()
        return _make_goal(self.template_id, self.name, tuple([sg[j][0] for j in ids]),
                          f"{self.template_id}: " + " & ".join(sorted([sg[j][1] for j in ids])), self.labels,
                          tuple([vals[c] for c in self.V[r].tolist()]))

    def body_ranks(self) -> np.ndarray:
        """Each row's position among the block's rows sorted by key. The key is the template prefix and the
        sorted sub-goal keys joined by " & "; that string order is the order of the tuples of sorted sub-goal
        keys unless one sub-goal key is a proper prefix of another that goes on with a character that sorts
        below " & " would (`_join_order_safe`); then the keys themselves are sorted."""
        n = len(self)
        if n == 0:
            return np.zeros(0, dtype=np.int64)
        keys = [k for _, k in self.subgoals]
        if not _join_order_safe(keys):
            ks = [self.key(r) for r in range(n)]
            out = np.empty(n, dtype=np.int64)
            out[sorted(range(n), key=ks.__getitem__)] = np.arange(n)
            return out
        rank = np.empty(len(keys), dtype=np.int64)  # each sub-goal's position in key order (equal keys: equal)
        uniq = sorted(set(keys))
        at = {k: i for i, k in enumerate(uniq)}
        rank[:] = [at[k] for k in keys]
        R = np.sort(rank[self.P], axis=1)
        order = np.lexsort(R.T[::-1])  # first column most significant
        out = np.empty(n, dtype=np.int64)
        out[order] = np.arange(n)
        return out


_BELOW_JOIN = re.compile(r"[\x00-\x1f]| [\x00-&]| $")


def _join_order_safe(keys: Sequence[str]) -> bool:
    """Whether " & ".join order of sorted key lists equals their tuple order for these keys: it can differ only
    where a key t = s + c... with s another key and c... sorting at or below " &" (a control character, a space
    then a character up to "&", or a trailing space)."""
    ks = set(keys)
    for t in ks:
        for m in _BELOW_JOIN.finditer(t):
            if t[:m.start()] in ks:
                return False
    return True


class GoalList(Sequence):
    """Goals in order, from lists of `GroundedGoal`s and `GoalBlock`s (see the module's docstring)."""

    def __init__(self, parts: Sequence):
        self.parts = [p for p in parts if len(p)]
        self._starts = np.cumsum([0] + [len(p) for p in self.parts])
        self._made: dict[int, object] = {}

    def __len__(self) -> int:
        return int(self._starts[-1])

    def _locate(self, i: int):
        k = int(np.searchsorted(self._starts, i, side="right")) - 1
        return self.parts[k], i - int(self._starts[k])

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self[j] for j in range(*i.indices(len(self)))]
        i = int(i)
        if i < 0:
            i += len(self)
        if not 0 <= i < len(self):
            raise IndexError(i)
        g = self._made.get(i)
        if g is None:
            part, r = self._locate(i)
            g = part.goal(r) if isinstance(part, GoalBlock) else part[r]
            self._made[i] = g
        return g

    def __iter__(self):
        for i in range(len(self)):
            yield self[i]

    def template_ids(self) -> list:
        out: list = []
        for p in self.parts:
            if isinstance(p, GoalBlock):
                out.extend([p.template_id] * len(p))
            else:
                out.extend(getattr(g, "template_id", None) for g in p)
        return out

    def flat_subgoals(self) -> tuple[np.ndarray, np.ndarray, "callable"]:
        """(the object id of every goal's every sub-goal, flat, in goal order; each goal's sub-goal count; a
        function from a flat position to its `Subgoal`), as `inference.likelihood.GoalIndex` reads them."""
        ids, lens, objs = [], [], []
        for p in self.parts:
            if isinstance(p, GoalBlock):
                sub_ids = np.array([id(s) for s, _ in p.subgoals], dtype=np.int64)
                ids.append(sub_ids[p.P].reshape(-1))
                lens.append(np.full(len(p), p.P.shape[1], dtype=np.int64))
                objs.append((p.P.reshape(-1), [s for s, _ in p.subgoals]))
            else:
                flat = [s for g in p for s in g.subgoals]
                ids.append(np.fromiter(map(id, flat), dtype=np.int64, count=len(flat)))
                lens.append(np.array([len(g.subgoals) for g in p], dtype=np.int64))
                objs.append((None, flat))
        ids_a = np.concatenate(ids) if ids else np.zeros(0, dtype=np.int64)
        lens_a = np.concatenate(lens) if lens else np.zeros(0, dtype=np.int64)
        offsets = np.cumsum([0] + [len(x) for x in ids])

        def at(pos: int):
            k = int(np.searchsorted(offsets, pos, side="right")) - 1
            where, table = objs[k]
            j = pos - int(offsets[k])
            return table[int(where[j])] if where is not None else table[j]
        return ids_a, lens_a, at

    def index_table(self) -> tuple[list, np.ndarray]:
        """(the distinct sub-goals, by value, in order of first use over the goals' sub-goals in goal order; per
        goal the ids of its sub-goals in that list, padded with -1 to the longest goal): the table
        `inference.likelihood.GoalIndex` builds from the goals' sub-goals, made from the blocks' arrays."""
        ids: dict = {}
        by_id: dict = {}
        tables = []
        for p in self.parts:
            if isinstance(p, GoalBlock):
                flat = p.P.reshape(-1)
                first = np.full(len(p.subgoals), flat.size, dtype=np.int64)
                np.minimum.at(first, flat, np.arange(flat.size))  # each local sub-goal's first use
                used = np.flatnonzero(first < flat.size)
                local = np.full(len(p.subgoals), -1, dtype=np.int64)
                for j in used[np.argsort(first[used], kind="stable")].tolist():
                    local[j] = ids.setdefault(p.subgoals[j][0], len(ids))
                tables.append(local[p.P])
            else:
                k = max((len(g.subgoals) for g in p), default=0)
                t = np.full((len(p), k), -1, dtype=np.int64)
                for r, g in enumerate(p):
                    row = []
                    for s in g.subgoals:  # by identity first (a template's goals share their sub-goals)
                        j = by_id.get(id(s))
                        if j is None:
                            j = by_id[id(s)] = ids.setdefault(s, len(ids))
                        row.append(j)
                    t[r, :len(row)] = row
                tables.append(t)
        k = max([t.shape[1] for t in tables] + [1])
        G = np.full((len(self), k), -1, dtype=np.int64)
        for t, s in zip(tables, self._starts[:-1].tolist()):
            G[s:s + len(t), :t.shape[1]] = t
        return list(ids), G

    def key_ranks(self) -> np.ndarray:
        """Each goal's position among all goals sorted by key (`inference.posterior.key_ranks`), without making
        the block goals' keys: keys of different templates are in the order of their prefixes ("<id>: "; two
        prefixes differ before either ends), and within a template by `GoalBlock.body_ranks` or the keys."""
        n = len(self)
        out = np.empty(n, dtype=np.int64)
        # per part: its prefix and its rows' ranks within it; parts of one template share a prefix
        groups: dict[str, list] = {}
        for p, s in zip(self.parts, self._starts[:-1].tolist()):
            tids = {p.template_id} if isinstance(p, GoalBlock) else {getattr(g, "template_id", None) for g in p}
            prefix = f"{next(iter(tids))}: " if len(tids) == 1 and None not in tids else None
            groups.setdefault(prefix, []).append((p, s))
        if None in groups or any(len(v) > 1 for v in groups.values()):  # mixed parts: sort every key
            keys = [g.key for g in self]
            out[sorted(range(n), key=keys.__getitem__)] = np.arange(n)
            return out
        base = 0
        for prefix in sorted(groups):
            (p, s), = groups[prefix]
            if isinstance(p, GoalBlock):
                r = p.body_ranks()
            else:
                keys = [g.key for g in p]
                r = np.empty(len(p), dtype=np.int64)
                r[sorted(range(len(p)), key=keys.__getitem__)] = np.arange(len(p))
            out[s:s + len(p)] = base + r
            base += len(p)
        return out
