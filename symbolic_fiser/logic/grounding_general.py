"""Grounding of templates beyond pick-and-place (states, concrete subjects, forall-exists, object slots of a
slot's type): a plain backtracking over the template's slots, one `GroundedGoal` per distinct set of sub-goals.

The slot rules are grounding.py's, with two more slot kinds:
  * ``[S]*`` (a free slot): one type of S present in the scene that need not differ from the other slots of S;
  * ``[S]k#a`` (an object slot of a slot's type): one object of the type that fills ``[S]k``.
Every object slot (``T#a`` and ``[S]k#a``) takes an object no other object slot takes.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from ..world import World
from .formula import Loc, ObjConst, ObjSlot, Slot, SlotObj, Template
from .shapes import Pattern, subgoal_patterns
from .subgoal import Subgoal


@dataclass(frozen=True)
class _Var:
    kind: str  # "S" a type slot, "O" an object slot of a type, "SO" an object slot of a type slot
    key: tuple
    label: str
    subclass: str | None = None  # S
    type: str | None = None  # O
    slot_var: int | None = None  # SO: the index of its type slot's variable


@dataclass(frozen=True)
class _GeneralPlan:
    patterns: tuple[Pattern, ...]
    variables: tuple[_Var, ...]
    refs: tuple[tuple, ...]  # per pattern: (subject ref, target ref, target-type ref), each a var index or a value


def _slot_key(slot: Slot, private) -> tuple:
    index = slot.index if slot.index is not None else ("_",) + private
    return ("S", slot.subclass, index)


@lru_cache(maxsize=256)
def _general_plan(template: Template) -> _GeneralPlan:
    patterns = subgoal_patterns(template.formula, source=template.source)
    variables: list[_Var] = []
    keys: dict[tuple, int] = {}

    def var(v: _Var) -> int:
        if v.key not in keys:
            keys[v.key] = len(variables)
            variables.append(v)
        return keys[v.key]

    def slot_var(slot: Slot, private) -> int:
        key = _slot_key(slot, private)
        label = f"[{slot.subclass}]" + ("" if slot.index is None else str(slot.index))
        return var(_Var("S", key, label, subclass=slot.subclass))

    def ref(x, private):
        if isinstance(x, Slot):
            return ("var", slot_var(x, private))
        if isinstance(x, ObjSlot):
            return ("var", var(_Var("O", ("O", x.type, x.letter), f"{x.type}#{x.letter}", type=x.type)))
        if isinstance(x, SlotObj):
            sv = slot_var(x.slot, private)
            return ("var", var(_Var("SO", ("SO", sv, x.letter), f"{variables[sv].label}#{x.letter}", slot_var=sv)))
        if isinstance(x, (Loc, ObjConst)):
            return ("value", x.name)
        return ("value", x)  # a type name, or None

    refs = []
    for k, p in enumerate(patterns):
        refs.append((ref(p.subject, (k, "subject")), ref(p.target, (k, "target")),
                     ref(p.target_type, (k, "target_type"))))
    # type slots first, then object slots, then object slots of type slots (their candidates need the type)
    order = sorted(range(len(variables)), key=lambda i: ("S", "O", "SO").index(variables[i].kind))
    remap = {old: new for new, old in enumerate(order)}
    variables = [variables[i] for i in order]
    variables = [_Var(v.kind, v.key, v.label, v.subclass, v.type, remap[v.slot_var]) if v.kind == "SO" else v
                 for v in variables]
    refs = [tuple(("var", remap[r[1]]) if r[0] == "var" else r for r in rs) for rs in refs]
    return _GeneralPlan(tuple(patterns), tuple(variables), tuple(refs))


def _type_of(name: str) -> str:
    return name.partition("#")[0]


def _name_order(name: str):
    base, _, k = name.partition("#")
    return (base, int(k) if k.isdigit() else -1, name)


def _symmetry(plan: _GeneralPlan) -> tuple[int, int] | None:
    """A pair (i, j), i < j, of object-slot variables such that some swap of object slots that maps i to j and
    the template's sub-goals onto themselves exists (goal 0: basket#a with basket#b and each ``#a`` with its
    ``#b``): a filling and its swapped twin give the same set of sub-goals, so only the one with the earlier
    candidate at i (the one the backtracking meets first) need be made. None: no such swap was found."""
    variables = plan.variables
    letters: dict = {}  # (kind, type or type slot) -> the letters of its object slots
    for v in variables:
        if v.kind == "O":
            letters.setdefault(("O", v.type), []).append(v.key[2])
        elif v.kind == "SO":
            letters.setdefault(("SO", v.slot_var), []).append(v.key[2])
    index = {v.key: i for i, v in enumerate(variables)}
    all_letters = sorted({x for ls in letters.values() for x in ls})
    for a_pos, a in enumerate(all_letters):
        for b in all_letters[a_pos + 1:]:
            swap = {}
            for i, v in enumerate(variables):  # the letter swap a <-> b on every object slot that has both
                if v.kind == "S":
                    continue
                group = ("O", v.type) if v.kind == "O" else ("SO", v.slot_var)
                if a in letters[group] and b in letters[group] and v.key[2] in (a, b):
                    other = v.key[:2] + (b if v.key[2] == a else a,)
                    swap[i] = index[other]
            if not swap:
                continue
            def moved(r):
                return ("var", swap.get(r[1], r[1])) if r[0] == "var" else r
            def shape(p, rs):  # the pattern with its slot terms replaced by the variables' refs
                return repr((p.quantifier, p.relation, p.target_closed, p.subject_states, p.target_states,
                             p.target_each, rs))
            same = sorted(shape(p, rs) for p, rs in zip(plan.patterns, plan.refs)) == sorted(
                shape(p, tuple(moved(r) for r in rs)) for p, rs in zip(plan.patterns, plan.refs))
            if same:
                i = min(swap)
                return i, swap[i]
    return None


@lru_cache(maxsize=256)
def _compiled(template: Template):
    """The plan, each pattern's readiness (the last variable it reads: it is resolved as soon as that one is
    filled; -1 for a pattern that reads none) and the variables it reads, and the symmetry (`_symmetry`)."""
    plan = _general_plan(template)
    reads = [tuple(sorted({r[1] for r in rs if r[0] == "var"})) for rs in plan.refs]
    ready = [max(rd) if rd else -1 for rd in reads]
    at_level = [tuple(k for k in range(len(plan.patterns)) if ready[k] == i) for i in range(len(plan.variables))]
    fixed = tuple(k for k in range(len(plan.patterns)) if ready[k] == -1)
    return plan, tuple(reads), tuple(at_level), fixed, _symmetry(plan)


@lru_cache(maxsize=256)
def _differs(template: Template) -> tuple[tuple[int, ...], ...]:
    """Per variable: the earlier type slots whose type it must differ from (same subclass, different index;
    a free slot "*" differs from nothing)."""
    vs = _general_plan(template).variables
    return tuple(tuple(j for j in range(i) if v.kind == "S" and v.key[2] != "*" and vs[j].kind == "S"
                       and vs[j].subclass == v.subclass and vs[j].key[2] != "*") for i, v in enumerate(vs))


def _value(r, values):
    return values[r[1]] if r[0] == "var" else r[1]


_FAIL = object()


def _resolver(plan: _GeneralPlan, world: World, present):
    """(resolve, made): ``resolve(k, values)`` is the id in `made` (a list of (sub-goal, key), one per distinct
    sub-goal) of pattern k's sub-goal on the filled values, or -1 if it can never be met on the scene.
    Both grounders resolve their sub-goals with it."""
    from .grounding import subgoal_key
    ids: dict = {}  # sub-goal fields -> id in made
    made: list = []

    def resolve(k, values) -> int:
        p = plan.patterns[k]
        sr, tr, ttr = plan.refs[k]
        subject = _value(sr, values)
        target = _value(tr, values)
        ttype = _value(ttr, values)
        if target is not None:
            ttype = _type_of(target)
        if p.relation is not None and target is None and ttype not in present:
            return -1  # an existential target with none in the scene: never met
        if p.quantifier == "the":
            sub_name, stype = subject, _type_of(subject)
            if sub_name not in world:
                return -1
        else:
            sub_name, stype = None, subject
            if p.quantifier == "exists" and stype not in present:
                return -1
        key = (p.quantifier, stype, p.relation, target, ttype, p.target_closed, sub_name, p.subject_states,
               p.target_states, p.target_each)
        got = ids.get(key)
        if got is None:
            sg = Subgoal(*key)
            got = ids[key] = len(made)
            made.append((sg, subgoal_key(sg)))
        return got

    return resolve, made


def ground_general(template: Template, world: World, subclass_types) -> list:
    """Every grounded goal of `template` on `world` (one per distinct set of sub-goals, in the backtracking's
    order: type slots, then object slots, then object slots of type slots; candidates in taxonomy / name order).

    Each sub-goal is resolved as soon as the variables it reads are filled (a sub-goal that can never be met
    prunes the whole branch) and memoised on those values; a filling whose swapped twin (`_symmetry`) comes
    earlier is not made (it would repeat the twin's key)."""
    from .grounding import _make_goal
    plan, reads, at_level, fixed, sym = _compiled(template)
    differs = _differs(template)
    variables = plan.variables
    n = len(variables)
    present = world.types_present()
    labels = tuple(v.label for v in plan.variables)
    out: dict = {}
    memo = [dict() for _ in plan.patterns]
    prefix = f"{template.id}: "
    tid, tname = template.id, template.name

    resolve_id, sgs = _resolver(plan, world, present)

    def resolve(k, values):
        """Pattern k's (sub-goal, key) on the filled values, or _FAIL if it can never be met on the scene."""
        got = resolve_id(k, values)
        return _FAIL if got < 0 else sgs[got]

    values: list = [None] * n
    resolved: list = [None] * len(plan.patterns)
    for k in fixed:
        resolved[k] = resolve(k, values)
        if resolved[k] is _FAIL:
            return []
    type_candidates = [[t for t in subclass_types.get(v.subclass, ()) if t in present] if v.kind == "S" else None
                       for v in variables]
    object_candidates: dict = {}
    position: dict = {}  # object -> its position among its type's candidates (the symmetry's order)

    def objects_of(t):
        if t not in object_candidates:
            object_candidates[t] = sorted(world.of_type(t), key=_name_order)
            position.update((o, j) for j, o in enumerate(object_candidates[t]))
        return object_candidates[t]

    used_objects: set = set()
    sym_i, sym_j = sym if sym is not None else (-1, -1)

    def settle(i) -> bool:
        for k in at_level[i]:
            rd = reads[k]
            mk = (values[rd[0]], values[rd[1]]) if len(rd) == 2 else \
                values[rd[0]] if len(rd) == 1 else tuple([values[r] for r in rd])
            got = memo[k].get(mk)
            if got is None:
                got = memo[k][mk] = resolve(k, values)
            if got is _FAIL:
                return False
            resolved[k] = got
        return True

    def leaf():
        key = prefix + " & ".join(sorted([g[1] for g in resolved]))
        if key not in out:
            out[key] = _make_goal(tid, tname, tuple([g[0] for g in resolved]), key, labels, tuple(values))

    def rec(i):
        if i == n:
            leaf()
            return
        v = variables[i]
        if v.kind == "S":
            taken = {values[j] for j in differs[i]}
            for t in type_candidates[i]:
                if t in taken:  # same subclass, different index: different types
                    continue
                values[i] = t
                if settle(i):
                    rec(i + 1)
            return
        t = v.type if v.kind == "O" else values[v.slot_var]
        last = i == n - 1
        for o in objects_of(t):
            if o in used_objects:
                continue
            if i == sym_j and position[o] < position[values[sym_i]]:
                continue  # the swapped twin of this filling came first
            values[i] = o
            if last:  # the leaves, inline (most of the work: one call less per grounding)
                if settle(i):
                    leaf()
                continue
            used_objects.add(o)
            if settle(i):
                rec(i + 1)
            used_objects.discard(o)

    rec(0)
    return list(out.values())


# -- the same grounding, level by level over arrays (for the templates with tens of thousands of fillings) -----
def ground_general_block(template: Template, world: World, subclass_types):
    """`ground_general`'s goals as a `goal_list.GoalBlock` (the goals made only when asked for): the
    backtracking done one variable at a time over an array of partial fillings, in the same order (each
    filling's candidates in order, filling by filling: the depth-first order), with the same rules (different
    types per indexed subclass slot, every object slot its own object, the symmetry's twin skipped, a filling
    dropped as soon as one of its sub-goals can never be met) and the same de-duplication (the first filling of
    each set of sub-goals). None when the template has no variables (`ground_general` then does it)."""
    import numpy as np

    from .goal_list import GoalBlock
    plan, reads, at_level, fixed, sym = _compiled(template)
    differs = _differs(template)
    variables = plan.variables
    n = len(variables)
    if n == 0:
        return None
    present = world.types_present()
    vals: list = []  # value code -> type or object name
    code: dict = {}

    def enc(x) -> int:
        c = code.get(x)
        if c is None:
            c = code[x] = len(vals)
            vals.append(x)
        return c

    resolve, sgs = _resolver(plan, world, present)  # as ground_general's: made id -> (sub-goal, key)

    empty = [None] * n
    fixed_ids = {}
    for k in fixed:
        got = resolve(k, empty)
        if got < 0:
            return GoalBlock.empty(template, tuple(v.label for v in variables))
        fixed_ids[k] = got
    position: dict = {}
    by_type: dict = {}  # type -> codes of its objects in name order

    def objects_of(t):
        out = by_type.get(t)
        if out is None:
            names = sorted(world.of_type(t), key=_name_order)
            position.update((o, j) for j, o in enumerate(names))
            out = by_type[t] = np.array([enc(o) for o in names], dtype=np.int64)
        return out

    # the types each variable may take (to skip all-different tests between objects that cannot be equal)
    type_sets: list = []
    for v in variables:
        if v.kind == "S":
            type_sets.append(None)
        elif v.kind == "O":
            type_sets.append({v.type})
        else:
            type_sets.append(set(subclass_types.get(variables[v.slot_var].subclass, ())))
    clash = [[j for j in range(i) if type_sets[j] is not None and type_sets[i] & type_sets[j]]
             if v.kind != "S" else list(differs[i]) for i, v in enumerate(variables)]
    # the last level at which each variable's column is read (by a later variable or a sub-goal)
    last_use = [-1] * n
    for i, v in enumerate(variables):
        for j in clash[i] + ([v.slot_var] if v.kind == "SO" else []):
            last_use[j] = max(last_use[j], i)
    sym_i, sym_j = sym if sym is not None else (-1, -1)
    if sym is not None:
        last_use[sym_i] = max(last_use[sym_i], sym_j)
    for k, rd in enumerate(reads):
        for j in rd:
            last_use[j] = max(last_use[j], max(rd))
    # rows: the partial fillings, in depth-first order; per level, each row's parent row at the level before,
    # the value it took and the sub-goals it resolved; `live`: the columns still to be read, for the rows now
    parents: list = []
    level_values: list = []
    level_pats: list = []
    live: dict = {}
    m = 1
    for i, v in enumerate(variables):
        if v.kind == "SO":  # candidates depend on the row: the objects of the type its type slot took
            tcol = live[v.slot_var]
            tcodes = np.unique(tcol)
            cand_of = {int(t): objects_of(vals[int(t)]) for t in tcodes}
            counts = np.zeros(m, dtype=np.int64)
            for t, c in cand_of.items():
                counts[tcol == t] = len(c)
            rows = np.repeat(np.arange(m), counts)
            within = np.arange(rows.size) - np.repeat(np.cumsum(counts) - counts, counts)
            new = np.empty(rows.size, dtype=np.int64)
            trow = tcol[rows]
            for t, c in cand_of.items():
                sel = trow == t
                new[sel] = c[within[sel]]
        else:
            if v.kind == "S":
                cands = np.array([enc(t) for t in subclass_types.get(v.subclass, ()) if t in present],
                                 dtype=np.int64)
            else:
                cands = objects_of(v.type)
            rows = np.repeat(np.arange(m), cands.size)
            new = np.tile(cands, m)
        keep = np.ones(rows.size, dtype=bool)
        for j in clash[i]:  # S: same subclass, another index; objects: every object slot its own object
            keep &= new != live[j][rows]
        if i == sym_j:  # the swapped twin of this filling came first
            pos = np.zeros(len(vals), dtype=np.int64)
            for o, j in position.items():
                pos[code[o]] = j
            keep &= pos[new] >= pos[live[sym_i][rows]]
        rows, new = rows[keep], new[keep]
        live = {j: a[rows] for j, a in live.items() if last_use[j] >= i}
        live[i] = new
        pats: dict = {}
        for k in at_level[i]:  # sub-goals resolved now: one look-up per distinct value of what they read
            rd = reads[k]
            uniq, inv = _unique_rows(np.stack([live[j] for j in rd], axis=1))
            res = np.empty(len(uniq), dtype=np.int64)
            for u, row in enumerate(uniq.tolist()):
                values = list(empty)
                for r, c in zip(rd, row):
                    values[r] = vals[c]
                res[u] = resolve(k, values)
            got = res[inv]
            ok = got >= 0
            if not ok.all():
                rows, new, got = rows[ok], new[ok], got[ok]
                pats = {kk: a[ok] for kk, a in pats.items()}
                live = {j: a[ok] for j, a in live.items()}
            pats[k] = got
        parents.append(rows)
        level_values.append(new)
        level_pats.append(pats)
        m = rows.size
        if m == 0:
            return GoalBlock.empty(template, tuple(v.label for v in variables))
    # the whole fillings: back from the last level through the parents
    V = np.empty((m, n), dtype=np.int64)
    P = np.empty((m, len(plan.patterns)), dtype=np.int64)
    for k, got in fixed_ids.items():
        P[:, k] = got
    idx = np.arange(m)
    for i in range(n - 1, -1, -1):
        V[:, i] = level_values[i][idx]
        for k, got in level_pats[i].items():
            P[:, k] = got[idx]
        idx = parents[i][idx]
    # one goal per distinct set of sub-goal keys: the first filling that makes it
    key_id: dict = {}
    kid = np.array([key_id.setdefault(key, len(key_id)) for _, key in sgs], dtype=np.int64)
    first = _first_of_each(np.sort(kid[P], axis=1))
    return GoalBlock(template.id, template.name, tuple(v.label for v in variables), tuple(vals),
                     V[first], tuple(sgs), P[first])


def _packed(M):
    """The rows of a non-negative int matrix as few int64 columns (several small values per column), so that
    two rows are equal exactly when their packed rows are."""
    import numpy as np
    n, k = M.shape
    if k == 0:
        return [np.zeros(n, dtype=np.int64)]
    bits = max(1, int(M.max(initial=0)).bit_length())
    per = max(1, 62 // bits)
    out = []
    for a in range(0, k, per):
        col = np.zeros(n, dtype=np.int64)
        for j in range(a, min(k, a + per)):
            col = (col << bits) | M[:, j]
        out.append(col)
    return out


def _unique_rows(M):
    """(the distinct rows of M, in sorted order, and per row the index of its distinct row)."""
    import numpy as np
    cols = _packed(M)
    if len(cols) == 1:
        _, first, inv = np.unique(cols[0], return_index=True, return_inverse=True)
        return M[first], inv.reshape(-1)
    order = np.lexsort(cols[::-1])
    new = np.ones(len(order), dtype=bool)
    new[1:] = np.any([c[order][1:] != c[order][:-1] for c in cols], axis=0)
    group = np.cumsum(new) - 1
    inv = np.empty(len(order), dtype=np.int64)
    inv[order] = group
    return M[order[new]], inv


def _first_of_each(M):
    """The indices of the first row of each distinct row of M, in row order."""
    import numpy as np
    if M.shape[0] == 0:
        return np.zeros(0, dtype=np.int64)
    cols = _packed(M)
    if len(cols) == 1:
        _, first = np.unique(cols[0], return_index=True)
        return np.sort(first)
    order = np.lexsort(cols[::-1])  # stable: equal rows keep their order, the first one leads its group
    new = np.ones(len(order), dtype=bool)
    new[1:] = np.any([c[order][1:] != c[order][:-1] for c in cols], axis=0)
    return np.sort(order[new])
