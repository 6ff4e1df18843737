"""Grounding: every way to fill a template's slots on one scene, as `GroundedGoal`s of concrete `Subgoal`s.

Slot rules (spec section 4):
  * a subclass slot ``[S]k`` takes one type of subclass S of which the scene has at least one object;
    slots with the same S and the same k take the same type, different k (an unindexed slot counts as its own k)
    different types;
  * a concrete-object slot ``T#a`` takes one object of type T of the scene; different letters, different objects;
  * locations and literal types stay as written.
A grounding whose goal cannot be met on the scene at all is left out: an existential target type (``exists y:
box``) or an existential subject type with no object in the scene. Two fillings that give the same set of
sub-goals are one goal (conjunction is unordered): `GroundedGoal.key` is the template id plus the sorted
sub-goals, and `ground` returns each key once, in a fixed order (slot candidates in taxonomy / name order).

Ground from what the agent sees: the current world or ``observation.initial_world`` (the same objects, so the
same slot candidates). Never from ground truth.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from functools import lru_cache
from operator import itemgetter
from typing import Iterable

from ..world import World
from .formula import Loc, ObjConst, ObjSlot, Slot, SlotObj, Template
from .shapes import Pattern, subgoal_patterns
from .subgoal import Subgoal, state_text


def subgoal_key(s: Subgoal) -> str:
    """A sub-goal as a short text (unique per sub-goal): ``forall fork inside bucket#0``, ``forall cube inside some
    box closed``; with the whole benchmark's fields: ``forall shirt [not dusty] ontop bed``, ``forall apple
    [sliced] inside some plate each``, ``the rag#1 [soaked] inside some bucket``, ``the oven [not stained]``."""
    subject = s.subject if s.subject is not None else s.subject_type
    if s.relation is None:
        return f"{s.quantifier} {subject} [{state_text(s.subject_states)}]"
    if s.target is not None:
        target = s.target
    else:
        target = "some " + s.target_type + (" each" if s.target_each else "")
    states = f" [{state_text(s.subject_states)}]" if s.subject_states else ""
    tstates = f" [{state_text(s.target_states)}]" if s.target_states else ""
    return f"{s.quantifier} {subject}{states} {s.relation} {target}{tstates}{' closed' if s.target_closed else ''}"


def goal_key(template_id: int | None, subgoals: Iterable[Subgoal]) -> str:
    body = " & ".join(sorted(subgoal_key(s) for s in subgoals))
    return body if template_id is None else f"{template_id}: {body}"


@dataclass(frozen=True, slots=True)
class GroundedGoal:
    template_id: int
    name: str
    subgoals: tuple[Subgoal, ...]
    key: str
    slot_labels: tuple[str, ...] = field(default=(), compare=False, repr=False)  # the template's slots, as written
    slot_values: tuple[str, ...] = field(default=(), compare=False, repr=False)  # what filled each

    @property
    def bindings(self) -> tuple[tuple[str, str], ...]:
        """(slot as written, what filled it): ``(("[cutlery]0", "fork"), ("bucket#a", "bucket#0"), ...)``."""
        return tuple(zip(self.slot_labels, self.slot_values))

    def satisfied(self, world: World) -> bool:
        return all(s.satisfied(world) for s in self.subgoals)

    def unsatisfied_subgoals(self, world: World) -> tuple[Subgoal, ...]:
        return tuple(s for s in self.subgoals if not s.satisfied(world))

    @property
    def qsvos(self) -> tuple[tuple[str, str, str, str], ...]:
        return tuple(s.qsvo for s in self.subgoals)

    @property
    def subgoal_set(self) -> frozenset[Subgoal]:
        return frozenset(self.subgoals)

    def text(self) -> str:
        """The grounded goal in the goal language (one conjunct per sub-goal)."""
        from .printer import format_subgoal
        return " and ".join(format_subgoal(s) for s in self.subgoals)


# Fast construction, as `world.make_obj`: the frozen dataclass __init__ goes through object.__setattr__ once per
# field; a scene grounds ~700 goals, so `ground` sets the slots directly (same object, about half the cost).
_new_goal = object.__new__
_goal_setters = tuple(GroundedGoal.__dict__[f].__set__
                      for f in ("template_id", "name", "subgoals", "key", "slot_labels", "slot_values"))


def _make_goal(template_id: int, name: str, subgoals: tuple, key: str, slot_labels: tuple,
               slot_values: tuple) -> GroundedGoal:
    """``GroundedGoal(...)`` without the frozen-dataclass overhead."""
    g = _new_goal(GroundedGoal)
    s_tid, s_name, s_subgoals, s_key, s_labels, s_values = _goal_setters
    s_tid(g, template_id)
    s_name(g, name)
    s_subgoals(g, subgoals)
    s_key(g, key)
    s_labels(g, slot_labels)
    s_values(g, slot_values)
    return g


# -- per-template plan (cached: templates are immutable) -----------------------------------------------------
#
# A template's slots are its variables: ("S", subclass, k) for a subclass slot, ("O", type, letter) for an object
# slot. Variables that must all differ form a group (one per subclass / per type). Groups that share a sub-goal
# (24: a cutlery slot and a bucket slot) form a component; components are independent, so a grounding is one
# choice per component, and each choice's sub-goals are built once, not once per grounding.
@dataclass(frozen=True)
class _Group:
    variables: tuple[int, ...]
    symmetric: bool  # its variables are interchangeable: fill with combinations, not permutations


@dataclass(frozen=True)
class _Component:
    groups: tuple[_Group, ...]
    patterns: tuple[int, ...]  # the sub-goals whose slots are in this component


@dataclass(frozen=True)
class _Plan:
    patterns: tuple[Pattern, ...]
    variables: tuple[tuple, ...]  # ordered component by component, group by group
    components: tuple[_Component, ...]
    fixed: tuple[int, ...]  # sub-goals without slots
    order: tuple[int, ...] | None  # template position of each built sub-goal (None: already in template order)
    labels: tuple[str, ...]
    subj_var: tuple[int | None, ...]  # per pattern: the variable filling its subject (None: a literal type)
    tgt_var: tuple[int | None, ...]  # per pattern: the variable filling its target (None: not an object slot)


def _const_target(p: Pattern) -> tuple[str | None, str | None]:
    if isinstance(p.target, Loc):
        return p.target.name, p.target.name
    if isinstance(p.target, ObjConst):
        return p.target.name, p.target.type
    if isinstance(p.target, ObjSlot):
        return None, p.target.type
    return None, p.target_type


@lru_cache(maxsize=256)
def _plan(template: Template) -> _Plan:
    patterns = subgoal_patterns(template.formula, source=template.source)
    variables: list[tuple] = []
    subj_var: list[int | None] = []
    tgt_var: list[int | None] = []

    def var(v: tuple) -> int:
        if v not in variables:
            variables.append(v)
        return variables.index(v)

    for k, p in enumerate(patterns):
        if isinstance(p.subject, Slot):  # an unindexed slot is a slot of its own: give it a private index
            idx = p.subject.index if p.subject.index is not None else ("_", k)
            subj_var.append(var(("S", p.subject.subclass, idx)))
        else:
            subj_var.append(None)
        tgt_var.append(var(("O", p.target.type, p.target.letter)) if isinstance(p.target, ObjSlot) else None)

    # groups (must differ), then components (groups linked by a sub-goal), in first-use order
    group_key = [v[:2] for v in variables]
    group_names = list(dict.fromkeys(group_key))
    parent = list(range(len(group_names)))

    def find(i):
        while parent[i] != i:
            i = parent[i]
        return i

    for k in range(len(patterns)):
        gs = [group_names.index(group_key[v]) for v in (subj_var[k], tgt_var[k]) if v is not None]
        for g in gs[1:]:
            parent[find(g)] = find(gs[0])
    comp_of_group = [find(g) for g in range(len(group_names))]
    comp_ids = list(dict.fromkeys(comp_of_group))
    # new variable order: component by component, group by group, first use within a group
    order_vars = [i for c in comp_ids for g, gname in enumerate(group_names) if comp_of_group[g] == c
                  for i, v in enumerate(variables) if group_key[i] == gname]
    remap = {old: new for new, old in enumerate(order_vars)}
    variables = [variables[i] for i in order_vars]
    subj_var = [remap[v] if v is not None else None for v in subj_var]
    tgt_var = [remap[v] if v is not None else None for v in tgt_var]

    def shape(swap: dict[int, int]):
        """The multiset of sub-goals with variables renamed by `swap` (to test interchangeability)."""
        out = []
        for k, p in enumerate(patterns):
            sv = swap.get(subj_var[k], subj_var[k])
            tv = swap.get(tgt_var[k], tgt_var[k])
            out.append(repr((p.quantifier, sv if sv is not None else p.subject, p.relation,
                             tv if tv is not None else _const_target(p), p.target_closed)))
        return sorted(out)

    base = shape({})
    components = []
    for c in comp_ids:
        groups = []
        for g, gname in enumerate(group_names):
            if comp_of_group[g] != c:
                continue
            vs = tuple(i for i, v in enumerate(variables) if v[:2] == gname)
            sym = all(shape({i: j, j: i}) == base for i, j in itertools.combinations(vs, 2))
            groups.append(_Group(vs, sym))
        cvars = {i for gr in groups for i in gr.variables}
        pats = tuple(k for k in range(len(patterns)) if subj_var[k] in cvars or tgt_var[k] in cvars)
        components.append(_Component(tuple(groups), pats))
    fixed = tuple(k for k in range(len(patterns)) if subj_var[k] is None and tgt_var[k] is None)
    built = [k for c in components for k in c.patterns] + list(fixed)
    order = None if built == list(range(len(patterns))) else tuple(built.index(k) for k in range(len(patterns)))
    labels = tuple(f"[{v[1]}]{'' if isinstance(v[2], tuple) else v[2]}" if v[0] == "S" else f"{v[1]}#{v[2]}"
                   for v in variables)
    return _Plan(patterns, tuple(variables), tuple(components), fixed, order, labels, tuple(subj_var),
                 tuple(tgt_var))


def _fillings(component: _Component, candidates: list[list[str]]):
    """Every filling of a component's variables that respects its all-different groups."""
    per_group = []
    for g in component.groups:
        pick = itertools.combinations if g.symmetric else itertools.permutations
        per_group.append(list(pick(candidates[g.variables[0]], len(g.variables))))
    if len(per_group) == 1:
        return per_group[0]
    return [tuple(itertools.chain.from_iterable(c)) for c in itertools.product(*per_group)]


def _make_subgoal(p: Pattern, subject: str, target: str | None, ttype: str | None,
                  made: dict | None = None) -> tuple[Subgoal, str]:
    """The sub-goal and its key; `made` (optional): the ones made so far, so equal sub-goals of several
    templates are one object (cheaper to build, and to tell apart downstream)."""
    if made is None:
        sg = Subgoal(p.quantifier, subject, p.relation, target, ttype, p.target_closed)
        return sg, subgoal_key(sg)
    k = (p.quantifier, subject, p.relation, target, ttype, p.target_closed)
    out = made.get(k)
    if out is None:
        sg = Subgoal(*k)
        out = made[k] = (sg, subgoal_key(sg))
    return out


def _pick_and_place(p: Pattern) -> bool:
    """A v2-shaped pattern (spec section 4): what the fast grounder below handles."""
    return (p.quantifier in ("forall", "exists") and p.relation is not None and not p.subject_states
            and not p.target_states and not p.target_each and not isinstance(p.target, SlotObj)
            and not isinstance(p.target_type, Slot)
            and (not isinstance(p.subject, Slot) or p.subject.index != "*"))


@lru_cache(maxsize=256)
def _is_pick_and_place(template: Template) -> bool:
    return all(_pick_and_place(p) for p in subgoal_patterns(template.formula, source=template.source))


def _subclass_types(world: World, domain) -> dict:
    if domain is not None:
        return domain.subclass_types
    subclass_types: dict = {}
    for o in world:
        types = subclass_types.setdefault(o.subclass, [])
        if o.type not in types:
            types.append(o.type)
    return subclass_types


def _candidates(plan, world, domain) -> list[list[str]] | None:
    """Each variable's candidate values on the scene (subclass types present, objects of a type in name order),
    or None when the goal can never be met there (an existential over an absent type)."""
    present = world.types_present()
    for p in plan.patterns:
        if p.target is None and p.target_type not in present:
            return None
        if p.quantifier == "exists" and isinstance(p.subject, str) and p.subject not in present:
            return None
    subclass_types = _subclass_types(world, domain)
    return [[t for t in subclass_types.get(v[1], ()) if t in present] if v[0] == "S"
            else sorted(world.of_type(v[1]), key=_name_order) for v in plan.variables]


def ground(template: Template, world: World, domain=None, _made: dict | None = None) -> list[GroundedGoal]:
    """Every grounded goal of `template` on `world` that obeys the slot rules, each once.

    `domain` gives the subclass → types table (taxonomy order); without it the scene's own objects say which
    types belong to a subclass (the two agree on HandMeThat scenes). `_made`: sub-goals already made on this
    world (`ground_all` shares them between templates)."""
    if not _is_pick_and_place(template):
        from .grounding_general import ground_general
        return ground_general(template, world, _subclass_types(world, domain))
    plan = _plan(template)
    candidates = _candidates(plan, world, domain)
    if candidates is None:
        return []

    # per component: every filling with the sub-goals it makes (built once per filling)
    parts = []
    offset = 0
    made = _made if _made is not None else {}
    for comp in plan.components:
        nvars = sum(len(g.variables) for g in comp.groups)
        # per sub-goal of the component: where its subject and target come from (a slot value or a constant)
        specs = []
        for k in comp.patterns:
            p = plan.patterns[k]
            sv, tv = plan.subj_var[k], plan.tgt_var[k]
            ctarget, ttype = _const_target(p)
            specs.append((p, None if sv is None else sv - offset, None if tv is None else tv - offset,
                          p.subject, ctarget, ttype, p.quantifier, p.relation, p.target_closed))
        choices = []
        for values in _fillings(comp, candidates):
            sgs, keys = [], []
            for p, si, ti, subject, target, ttype, q, rel, closed in specs:
                if si is not None:
                    subject = values[si]
                if ti is not None:
                    target = values[ti]
                made_sg = made.get((q, subject, rel, target, ttype, closed))  # `_make_subgoal`'s memo
                if made_sg is None:
                    made_sg = _make_subgoal(p, subject, target, ttype, made)
                sgs.append(made_sg[0])
                keys.append(made_sg[1])
            choices.append((tuple(sgs), keys, values))
        if not choices:
            return []
        parts.append(choices)
        offset += nvars
    fixed_sgs, fixed_keys = [], []
    for k in plan.fixed:
        p = plan.patterns[k]
        ctarget, ttype = _const_target(p)
        sg, key = _make_subgoal(p, p.subject, ctarget, ttype, _made)
        fixed_sgs.append(sg)
        fixed_keys.append(key)
    prefix = f"{template.id}: "
    out: dict[str, GroundedGoal] = {}
    tid, tname, labels, order = template.id, template.name, plan.labels, plan.order
    reorder = None if order is None else (itemgetter(*order) if len(order) > 1 else None)
    fixed_sgs = tuple(fixed_sgs)
    if not parts:
        parts = [[(fixed_sgs, fixed_keys, ())]]
    elif fixed_sgs:  # the slot-free sub-goals go with every choice of the last component: join them once
        parts[-1] = [(s_ + fixed_sgs, k_ + fixed_keys, v_) for s_, k_, v_ in parts[-1]]
    # one goal per combination of component choices: its sub-goals, their keys and the slot values, in
    # component order (then put back in template order); the key is made first, to skip repeats cheaply
    if len(parts) == 1:
        combos = ((c,) for c in parts[0])
    else:
        combos = itertools.product(*parts)
    for combo in combos:
        if len(combo) == 1:
            sgs, keys, values = combo[0]
            keys = sorted(keys)
        elif len(combo) == 2:
            (s1, k1, v1), (s2, k2, v2) = combo
            keys = k1 + k2
            keys.sort()
            sgs, values = s1 + s2, v1 + v2
        else:
            sgs, keys, values = (), [], ()
            for s_, k_, v_ in combo:
                sgs += s_
                keys += k_
                values += v_
            keys.sort()
        key = prefix + " & ".join(keys)
        if key in out:
            continue
        if reorder is not None:
            sgs = reorder(sgs)
        out[key] = _make_goal(tid, tname, sgs, key, labels, values)
    return list(out.values())


def ground_all(domain, world: World, *, exclude_satisfied: bool = False) -> list[GroundedGoal]:
    """All groundings of every template of `domain` on `world` (template order, then `ground`'s order).

    With ``exclude_satisfied`` goals already met on `world` are left out: pass the initial world (a goal met before
    the human acted gives the human nothing to do, so it cannot be the human's goal)."""
    goals: list[GroundedGoal] = []
    made: dict = {}  # equal sub-goals of different templates: one object
    for t in domain.templates:
        gs = ground(t, world, domain, made)
        if exclude_satisfied:
            gs = [g for g in gs if not g.satisfied(world)]
        goals.extend(gs)
    return goals


#: `ground_all_lazy` grounds a pick-and-place template as a block when it has at least this many fillings (fewer:
#: `ground`'s list, cheaper than the arrays' fixed cost)
BLOCK_MIN = 256


def ground_block(template: Template, world: World, domain=None, _made: dict | None = None,
                 min_fillings: int = 0):
    """`ground`'s goals of a pick-and-place template as a `goal_list.GoalBlock` (the goals made only when asked
    for): each component's fillings and their sub-goals as `ground` makes them, the combinations of the
    components' fillings over arrays (in `itertools.product`'s order), the first of each set of sub-goal keys.
    None for a template `ground` gives to the general grounder, or one with fewer than `min_fillings`
    combinations of slot values."""
    import numpy as np

    from .goal_list import GoalBlock
    from .grounding_general import _unique_rows
    if not _is_pick_and_place(template):
        return None
    plan = _plan(template)
    empty = GoalBlock.empty(template, plan.labels)
    candidates = _candidates(plan, world, domain)
    if candidates is None:
        return empty
    if min_fillings:
        n = 1
        for comp in plan.components:
            for g in comp.groups:
                c, r = len(candidates[g.variables[0]]), len(g.variables)
                n *= math.comb(c, r) if g.symmetric else math.perm(c, r)
        if n < min_fillings:
            return None
    made = _made if _made is not None else {}
    vals: list = []
    code: dict = {}
    sgs: list = []  # sub-goal id -> (sub-goal, key)
    sg_id: dict = {}

    def sid(made_sg) -> int:
        i = sg_id.get(id(made_sg[0]))
        if i is None:
            i = sg_id[id(made_sg[0])] = len(sgs)
            sgs.append(made_sg)
        return i

    comp_V, comp_P = [], []  # per component: (fillings, its variables) codes, (fillings, its sub-goals) ids
    offset = 0
    for comp in plan.components:
        nvars = sum(len(g.variables) for g in comp.groups)
        # `_fillings` over arrays: each group's combinations / permutations of its candidates, then their
        # product (the first group the slowest)
        per_group = []
        for g in comp.groups:
            cand = candidates[g.variables[0]]
            cc = np.array([code.setdefault(x, len(code)) for x in cand], dtype=np.int64)
            pick = itertools.combinations if g.symmetric else itertools.permutations
            idx = np.array(list(pick(range(len(cand)), len(g.variables))), dtype=np.int64)
            per_group.append(cc[idx].reshape(-1, len(g.variables)))
        vals.extend(list(code)[len(vals):])
        nf = int(np.prod([len(x) for x in per_group]))
        if nf == 0:
            return empty
        cols, inner = [], nf
        for x in per_group:
            inner //= len(x)
            cols.append(x[np.tile(np.repeat(np.arange(len(x)), inner), nf // (len(x) * inner))])
        Vc = np.concatenate(cols, axis=1)
        Pc = np.empty((nf, len(comp.patterns)), dtype=np.int64)
        for col, k in enumerate(comp.patterns):
            p = plan.patterns[k]
            sv, tv = plan.subj_var[k], plan.tgt_var[k]
            ctarget, ttype = _const_target(p)
            si = None if sv is None else sv - offset
            ti = None if tv is None else tv - offset
            read = [j for j in (si, ti) if j is not None]
            uniq, inv = _unique_rows(Vc[:, read])
            res = np.empty(len(uniq), dtype=np.int64)
            for u, row in enumerate(uniq.tolist()):
                subject = vals[row[0]] if si is not None else p.subject
                target = vals[row[-1]] if ti is not None else ctarget
                res[u] = sid(_make_subgoal(p, subject, target, ttype, made))
            Pc[:, col] = res[inv]
        comp_V.append(Vc)
        comp_P.append(Pc)
        offset += nvars
    fixed = [sid(_make_subgoal(plan.patterns[k], plan.patterns[k].subject, *_const_target(plan.patterns[k]), made))
             for k in plan.fixed]
    # every combination of the components' fillings, the first component the slowest (itertools.product)
    sizes = [len(Vc) for Vc in comp_V]
    total = int(np.prod(sizes)) if sizes else 1
    V_parts, P_parts = [], []
    inner = total
    for Vc, Pc, size in zip(comp_V, comp_P, sizes):
        inner //= size
        pick = np.tile(np.repeat(np.arange(size), inner), total // (size * inner))
        V_parts.append(Vc[pick])
        P_parts.append(Pc[pick])
    if fixed:
        P_parts.append(np.tile(np.array(fixed, dtype=np.int64), (total, 1)))
    V = np.concatenate(V_parts, axis=1) if V_parts else np.zeros((total, 0), dtype=np.int64)
    P = np.concatenate(P_parts, axis=1) if P_parts else np.zeros((total, 0), dtype=np.int64)
    if plan.order is not None:  # built component by component: back to the template's order
        P = P[:, list(plan.order)]
    key_id: dict = {}
    kid = np.array([key_id.setdefault(key, len(key_id)) for _, key in sgs], dtype=np.int64)
    from .grounding_general import _first_of_each
    first = _first_of_each(np.sort(kid[P], axis=1)) if P.shape[1] else np.arange(min(total, 1))
    return GoalBlock(template.id, template.name, plan.labels, tuple(vals), V[first], tuple(sgs), P[first])


def ground_all_lazy(domain, world: World):
    """`ground_all`'s goals, in the same order, as a `goal_list.GoalList`: the templates beyond pick-and-place
    (goal 0's tens of thousands of fillings) ground over arrays (`grounding_general.ground_general_block`) and
    their `GroundedGoal`s are made only when asked for; the others are `ground`'s lists."""
    from .goal_list import GoalList
    from .grounding_general import ground_general_block
    parts: list = []
    made: dict = {}
    for t in domain.templates:
        if _is_pick_and_place(t):
            block = ground_block(t, world, domain, made, min_fillings=BLOCK_MIN)
        else:
            block = ground_general_block(t, world, _subclass_types(world, domain))
        parts.append(block if block is not None else ground(t, world, domain, made))
    return GoalList(parts)


def _name_order(name: str):
    base, _, k = name.partition("#")
    return (base, int(k) if k.isdigit() else -1, name)
