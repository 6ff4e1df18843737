"""A belief over the hidden part of the scene: the domain's scene model conditioned on what the robot knows.

The scene model is the generator's own (`generation/scene.py`, from `domains/<d>/placement.json`): for each
subclass a number k of its types (uniform in the subclass's range), k of them uniformly, for each chosen type a
count n (uniform in the class's range, which depends on whether k > 1), objects ``type#0 .. type#n-1``, and for
each object a start position uniform over its type's allowed positions (a receptacle type as a position: one of
its objects, uniformly). Receptacles stand in locations only, and the receptacle types that hold other things
at the start are single-type subclasses with a fixed count (in HandMeThat: package, tray, bucket; three each);
`SceneModel` checks both, so the model factorises: subclasses are independent, and within a subclass every
object's position is independent given the counts.

Conditioning (`Evidence`): every known object exists (so ``notebook#2`` seen means n ≥ 3 and notebooks were
chosen), its place is known; an object the robot does not know lies in a container whose contents it has not
seen (not in `seen`). That gives each subclass an exact posterior over (k, chosen types, counts) by elementary
symmetric polynomials, and each unknown object the prior over its positions restricted to unseen containers.
What it leaves out: the generator keeps a scene only when a goal can be filled and the human's plan is long
enough, and the human's plan depends on where things are; both are evidence for plan recognition, not here.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from math import comb
from typing import Iterable, Mapping

import numpy as np

from ..actions.human import HumanAction
from ..generation.placement import Placement, load_placement
from ..generation.scene import _states as sample_states
from ..world import Obj, World, index_of, type_of
from .evidence import Evidence


class SceneModelError(ValueError):
    """A placement file whose scene model this belief cannot condition exactly (names the file and field)."""

    def __init__(self, path, field: str, message: str):
        super().__init__(f"{path}: field {field!r}: {message}")


def _pick(rng: np.random.Generator, p) -> int:
    """An index drawn with probabilities proportional to `p` (rng.choice without its per-call checks)."""
    c = np.cumsum(p)
    return min(int(np.searchsorted(c, rng.random() * c[-1], side="right")), len(c) - 1)


def _esp(w: np.ndarray) -> np.ndarray:
    """Elementary symmetric polynomials e_0..e_len(w) of the values `w`."""
    e = np.zeros(len(w) + 1)
    e[0] = 1.0
    for x in w:
        e[1:] = e[1:] + x * e[:-1]
    return e


def _esp_without(w: np.ndarray) -> np.ndarray:
    """Row i: e_0..e_{m-1} of `w` without its i-th value (prefix and suffix products, no subtraction)."""
    m = len(w)
    out = np.zeros((m, max(m, 1)))
    prefix = [np.ones(1)]
    for x in w:
        prefix.append(np.convolve(prefix[-1], [1.0, x]))
    suffix = np.ones(1)
    for i in range(m - 1, -1, -1):
        row = np.convolve(prefix[i], suffix)
        out[i, :len(row)] = row
        suffix = np.convolve(suffix, [1.0, w[i]])
    return out


@dataclass(frozen=True)
class SceneModel:
    """The placement's scene sample space, compiled for inference (one per domain, read-only)."""

    placement: Placement
    locations: tuple[str, ...]
    containers: tuple[str, ...]  # locations, then every object of the receptacle types that hold things at start
    fixed_count: Mapping[str, int]  # those receptacle types -> their (fixed) number of objects
    prior: Mapping[str, np.ndarray]  # type -> P(start container) over `containers`
    relation: Mapping[tuple[str, str], str]  # (type, container type) -> "inside" / "ontop"
    subclasses: tuple[tuple[str, str, tuple[str, ...]], ...]  # (class, subclass, types), the generator's order
    max_count: int
    cache: dict = field(default_factory=dict, compare=False, repr=False)  # subclass posteriors by their inputs

    @staticmethod
    def load(domain=None) -> "SceneModel":
        """The model of a domain folder (default: HandMeThat), compiled once per folder."""
        return _compile_domain(str(domain) if domain is not None else None)

    @staticmethod
    def from_placement(placement: Placement) -> "SceneModel":
        return _compile(placement)

    @property
    def n_locations(self) -> int:
        return len(self.locations)


@lru_cache(maxsize=4)
def _compile_domain(domain: str | None) -> SceneModel:
    return _compile(load_placement(domain))


def _compile(p: Placement) -> SceneModel:
    locations = tuple(t for sub in p.hierarchy["LOCATION"].values() for t in sub)
    loc_set = set(locations)
    holders: list[str] = []
    for name, info in p.types.items():
        for rel, c in info.positions:
            if c in loc_set:
                continue
            if info.cls == "RECEPTACLE":
                raise SceneModelError(p.path, f"types.{name}.positions",
                                      f"a receptacle placed in the receptacle {c!r}: the belief needs receptacles "
                                      "to stand in locations only")
            if c not in holders:
                holders.append(c)
    fixed: dict[str, int] = {}
    for c in holders:
        info = p.types[c]
        if info.cls != "RECEPTACLE":
            raise SceneModelError(p.path, f"types.{c}", "only locations and receptacles can hold things")
        types = p.hierarchy[info.cls][info.subclass]
        lo, hi = p.n_types_range(info.subclass, len(types))
        olo, ohi = p.n_objects_range(info.cls, info.subclass, several_types=False)
        if len(types) != 1 or (lo, hi) != (1, 1) or olo != ohi:
            raise SceneModelError(p.path, f"scene.n_objects.{info.cls}",
                                  f"{c!r} holds things at the start but its count is not fixed: the belief needs "
                                  "such receptacles to be present in every scene, in a fixed number")
        fixed[c] = olo
    containers = locations + tuple(f"{c}#{j}" for c in holders for j in range(fixed[c]))
    index = {c: i for i, c in enumerate(containers)}
    prior: dict[str, np.ndarray] = {}
    relation: dict[tuple[str, str], str] = {}
    for name, info in p.types.items():
        if info.cls == "LOCATION":
            continue
        v = np.zeros(len(containers))
        k = len(info.positions)
        for rel, c in info.positions:
            relation[(name, c)] = rel
            if c in loc_set:
                v[index[c]] += 1.0 / k
            else:
                for j in range(fixed[c]):
                    v[index[f"{c}#{j}"]] += 1.0 / (k * fixed[c])
        prior[name] = v
    subclasses = tuple((cls, sub, tuple(types)) for cls in p.classes if cls != "LOCATION"
                       for sub, types in p.hierarchy[cls].items())
    max_count = max(max(r[key][1] for key in ("one_type", "several_types"))
                    for r in list(p.scene["n_objects"].values()) + list(p.scene["n_objects_by_subclass"].values()))
    return SceneModel(p, locations, containers, fixed, prior, relation, subclasses, max_count)


@dataclass
class _Subclass:
    """The posterior of one subclass: over k, which types, and their counts."""

    cls: str
    name: str
    types: tuple[str, ...]
    ks: np.ndarray  # candidate k
    pk: np.ndarray  # P(k | evidence)
    w: np.ndarray  # [k, type]: the evidence's weight of a chosen type (mean over its counts)
    member: np.ndarray  # [k, type]: P(type chosen | k, evidence)
    count: np.ndarray  # [k, type, n]: P(n objects | chosen, k, evidence)
    required: np.ndarray  # bool per type: known to be present
    relaxed: bool  # the evidence was impossible under the model's ranges; wider ranges were used

    def joint(self) -> np.ndarray:
        """[type, n]: P(type chosen with n objects | evidence)."""
        return np.einsum("k,kt,ktn->tn", self.pk, self.member, self.count)

    def sample(self, rng: np.random.Generator) -> dict[str, int]:
        """Counts of the chosen types, drawn from the posterior."""
        ki = _pick(rng, self.pk)
        k = int(self.ks[ki])
        chosen = list(np.flatnonzero(self.required))
        free = [i for i in range(len(self.types)) if not self.required[i]]
        j = k - len(chosen)
        w = self.w[ki, free]
        # suffix tables: e[i][q] = e_q(w[i:])
        e = np.zeros((len(free) + 1, len(free) + 1))
        e[len(free), 0] = 1.0
        for i in range(len(free) - 1, -1, -1):
            e[i] = e[i + 1]
            e[i, 1:] += w[i] * e[i + 1, :-1]
        for i in range(len(free)):
            if j == 0:
                break
            p_in = w[i] * e[i + 1, j - 1] / e[i, j] if e[i, j] > 0 else 0.0
            if rng.random() < p_in:
                chosen.append(free[i])
                j -= 1
        out = {}
        for t in sorted(chosen):
            c = self.count[ki, t]
            out[self.types[t]] = _pick(rng, c)
        return out


def _subclass_posterior(model: SceneModel, cls: str, sub: str, types: tuple[str, ...], u: np.ndarray,
                        n_known: np.ndarray, req: np.ndarray) -> _Subclass:
    p = model.placement
    m = len(types)
    nmax = model.max_count
    required = req > 0
    n_req = int(required.sum())

    def build(k_range, n_range_of, floor_u: float):
        ks = np.arange(k_range[0], k_range[1] + 1)
        uu = np.maximum(u, floor_u)
        ns = np.arange(nmax + 1)
        # f[t, n] = [n >= req_t] * u_t ** (n - known_t)
        expo = np.maximum(ns[None, :] - n_known[:, None], 0)
        f_all = np.where(ns[None, :] >= req[:, None], uu[:, None] ** expo, 0.0)
        lik = np.zeros(len(ks))
        w = np.zeros((len(ks), m))
        member = np.zeros((len(ks), m))
        count = np.zeros((len(ks), m, nmax + 1))
        free = ~required
        cache: dict = {}  # the count range takes two values (k = 1, k > 1): compute each once
        for ki, k in enumerate(ks):
            rng_n = n_range_of(int(k))
            if rng_n not in cache:
                olo, ohi = rng_n
                mask = (ns >= olo) & (ns <= ohi)
                f = f_all * mask[None, :]
                wk = f.sum(axis=1) / max(int(mask.sum()), 1)
                sums = f.sum(axis=1, keepdims=True)
                cnt = np.divide(f, sums, out=np.zeros_like(f), where=sums > 0)
                wf = wk[free]
                cache[rng_n] = (wk, cnt, wf, _esp(wf), [None])
            wk, cnt, wf, e, ew = cache[rng_n]
            w[ki] = wk
            count[ki] = cnt
            if n_req > k:
                continue
            j = int(k) - n_req
            lik[ki] = np.prod(wk[required]) * (e[j] if j < len(e) else 0.0) / comb(m, int(k))
            member[ki, required] = 1.0
            if j > 0 and e[j] > 0:
                if ew[0] is None:
                    ew[0] = _esp_without(wf)
                member[ki, free] = wf * ew[0][:, j - 1] / e[j]
        return ks, lik, w, member, count

    lo, hi = p.n_types_range(sub, m)
    ks, lik, w, member, count = build((lo, hi), lambda k: p.n_objects_range(cls, sub, several_types=k > 1), 0.0)
    relaxed = False
    if not lik.sum() > 0:
        relaxed = True
        ks, lik, w, member, count = build((max(1, n_req), m), lambda k: (1, nmax), 1e-9)
        if not lik.sum() > 0:  # more known objects than the model allows at all
            ks, lik, w, member, count = build((n_req, n_req), lambda k: (0, nmax), 1e-9)
    pk = lik / lik.sum()
    return _Subclass(cls, sub, types, ks, pk, w, member, count, required, relaxed)


class SceneBelief:
    """P(hidden scene | what the robot knows). Build with `SceneBelief.from_view` (or from an `Evidence`)."""

    def __init__(self, model: SceneModel, evidence: Evidence):
        self.model = model
        self.evidence = evidence
        C = len(model.containers)
        L = model.n_locations
        self._cindex = {c: i for i, c in enumerate(model.containers)}
        self._lindex = {c: i for i, c in enumerate(model.locations)}
        seen = evidence.seen
        self._unseen = np.array([c not in seen for c in model.containers], dtype=float)
        # known objects by type: their indices and where they rest now
        self._known: dict[str, dict[int, str | None]] = {}
        for name in evidence.objects:
            obj = evidence.objects[name]
            if obj is not None and obj.is_location:
                continue
            i = index_of(name)
            if i is None:
                continue
            self._known.setdefault(type_of(name), {})[i] = evidence.root(name)
        # where each container rests: a row over locations; rows of unknown receptacles are uncertain
        self._roots = np.zeros((C, L))
        self._uncertain: list[int] = []
        loc_unseen = self._unseen[:L]
        for ci, c in enumerate(model.containers):
            if c in self._lindex:
                self._roots[ci, self._lindex[c]] = 1.0
            elif c in evidence.objects or c in evidence.placed:
                r = evidence.root(c)
                if r in self._lindex:
                    self._roots[ci, self._lindex[r]] = 1.0
            else:
                pr = model.prior[type_of(c)][:L] * loc_unseen
                if not pr.sum() > 0:  # nowhere left it could be: the evidence contradicts the model
                    pr = loc_unseen if loc_unseen.sum() > 0 else np.ones(L)
                self._roots[ci] = pr / pr.sum()
                self._uncertain.append(ci)
        # per type: mass of unseen start positions, and the position posterior of an unknown object
        self._u: dict[str, float] = {}
        self._post: dict[str, np.ndarray] = {}
        self.inconsistent: set[str] = set()
        for t, pr in model.prior.items():
            q = pr * self._unseen
            s = float(q.sum())
            self._u[t] = s
            if s > 0:
                self._post[t] = q / s
            else:
                self._post[t] = None  # filled on demand (an unknown object of it must exist: contradiction)
        self._subs: dict[str, _Subclass] = {}
        self._sub_of: dict[str, tuple[str, int]] = {}
        for cls, sub, types in model.subclasses:
            u = np.array([self._u[t] for t in types])
            n_known = np.array([len(self._known.get(t, {})) for t in types])
            req = np.array([max(self._known[t]) + 1 if t in self._known else 0 for t in types])
            key = (sub, u.tobytes(), n_known.tobytes(), req.tobytes())
            sp = model.cache.get(key)
            if sp is None:
                if len(model.cache) > 4096:
                    model.cache.clear()
                sp = model.cache[key] = _subclass_posterior(model, cls, sub, types, u, n_known, req)
            self._subs[sub] = sp
            for i, t in enumerate(types):
                self._sub_of[t] = (sub, i)
        self._joint = {sub: sp.joint() for sub, sp in self._subs.items()}
        self._table: np.ndarray | None = None
        self._cum: dict[str, np.ndarray] = {}

    # -- construction --------------------------------------------------------------------------------------
    @staticmethod
    def from_view(world_seen: World, seen: Iterable[str], actions: Iterable[HumanAction] = (),
                  model: SceneModel | None = None, unknown_states: Iterable[str] = ()) -> "SceneBelief":
        """The belief from the game's reading of the texts: the world of what was seen, the containers whose
        whole contents were seen, the human's actions, and (optionally) the objects whose states no look showed
        (`TextReader.unknown_states`)."""
        model = model or SceneModel.load()
        rel = {t: ("inside" if sub == "inside" else "ontop")
               for sub, ts in model.placement.hierarchy["LOCATION"].items() for t in ts}
        return SceneBelief(model, Evidence.build(world_seen, seen, actions, rel, unknown_states))

    @property
    def locations(self) -> tuple[str, ...]:
        return self.model.locations

    @property
    def relaxed_subclasses(self) -> tuple[str, ...]:
        """Subclasses whose evidence the model's count ranges cannot explain (wider ranges were used)."""
        return tuple(s for s, sp in self._subs.items() if sp.relaxed)

    # -- marginals -----------------------------------------------------------------------------------------
    def _position(self, t: str) -> np.ndarray:
        """P(start container) of an object of type `t` the robot does not know."""
        q = self._post.get(t)
        if q is None:
            self.inconsistent.add(t)
            L = self.model.n_locations
            q = np.zeros(len(self.model.containers))
            q[:L] = self._unseen[:L] if self._unseen[:L].sum() > 0 else 1.0
            q /= q.sum()
            self._post[t] = q
        return q

    def count_distribution(self, type_: str) -> np.ndarray:
        """P(the scene has n objects of `type_`), n = 0 .. max_count."""
        out = np.zeros(self.model.max_count + 1)
        if type_ not in self._sub_of:
            out[len(self._known.get(type_, {}))] = 1.0
            return out
        sub, i = self._sub_of[type_]
        out[:] = self._joint[sub][i]
        out[0] += max(0.0, 1.0 - out.sum())
        return out

    def p_exists(self, name: str) -> float:
        """P(an object of this name is in the scene)."""
        t, i = type_of(name), index_of(name)
        if i is None:
            return 1.0 if name in self.model.locations else 0.0
        if i in self._known.get(t, {}):
            return 1.0
        return float(self.count_distribution(t)[i + 1:].sum())

    def is_certain(self) -> bool:
        """Whether the belief is a point mass: no object the robot does not know can exist, and every known
        object was seen (its states are known), so every sampled world is the seen world."""
        if any(v is None for v in self.evidence.objects.values()):
            return False
        if any(loc not in self.evidence.objects for loc in self.model.locations):
            return False
        for _, _, types in self.model.subclasses:
            for t in types:
                if self.count_distribution(t)[len(self._known.get(t, {}))] < 1.0:
                    return False
        return True

    def implied_names(self) -> tuple[str, ...]:
        """Objects that must exist (a higher index of their type is known) but that the robot does not know:
        ``notebook#0`` and ``#1`` when only ``notebook#2`` was seen."""
        out = []
        for t, known in self._known.items():
            out.extend(f"{t}#{i}" for i in range(max(known) + 1) if i not in known)
        return tuple(sorted(out))

    def p_object_at(self, name: str) -> np.ndarray:
        """P(the object `name` exists and rests at each location), over `locations`."""
        t, i = type_of(name), index_of(name)
        L = self.model.n_locations
        known = self._known.get(t, {})
        if i in known:
            out = np.zeros(L)
            if known[i] in self._lindex:
                out[self._lindex[known[i]]] = 1.0
            return out
        if t not in self.model.prior:
            return np.zeros(L)
        return self.p_exists(name) * (self._position(t) @ self._roots)

    def p_type_at(self, type_: str) -> np.ndarray:
        """P(at least one object of `type_` rests at each location), over `locations`."""
        types, table = self.type_table()
        if type_ in self._type_row:
            return table[self._type_row[type_]].copy()
        out = np.zeros(self.model.n_locations)
        for r in self._known.get(type_, {}).values():  # a type the domain does not list: what is known only
            if r in self._lindex:
                out[self._lindex[r]] = 1.0
        return out

    def type_table(self) -> tuple[tuple[str, ...], np.ndarray]:
        """(types, P[type, location]) for every non-location type of the domain: P(at least one object of the
        type rests at the location). Unknown objects of a type start in containers drawn independently; those
        in a receptacle whose own place is unknown rest where it stands, so the objects of one type are
        correlated through it: P(none at L) = E_z[(1 - a - sum_r b_r z_r)^m] over z_r = [receptacle r at L],
        from the moments of that sum (independent receptacles)."""
        if self._table is not None:
            return self._types, self._table
        types = tuple(t for _, _, ts in self.model.subclasses for t in ts)
        self._types = types
        self._type_row = {t: i for i, t in enumerate(types)}
        T, L, jmax = len(types), self.model.n_locations, self.model.max_count
        joint = np.array([self.count_distribution(t) for t in types])  # [T, n]
        nk = np.array([len(self._known.get(t, {})) for t in types])
        hit = np.zeros((T, L), dtype=bool)
        for i, t in enumerate(types):
            for r in self._known.get(t, {}).values():
                if r in self._lindex:
                    hit[i, self._lindex[r]] = True
        n_idx = np.arange(jmax + 1)
        unknown_mass = (joint * (n_idx[None, :] > nk[:, None])).sum(axis=1)
        active = np.flatnonzero(unknown_mass > 0)
        table = hit.astype(float)
        if len(active):
            Q = np.array([self._position(types[i]) for i in active])  # [A, C]
            certain = np.ones(Q.shape[1], dtype=bool)
            certain[self._uncertain] = False
            a = Q[:, certain] @ self._roots[certain]  # [A, L]
            mom = np.zeros((jmax + 1, len(active), L))
            mom[0] = 1.0
            for ci in self._uncertain:
                b = Q[:, ci]
                if not b.any():
                    continue
                rho = self._roots[ci][None, :]
                new = mom.copy()
                for j in range(1, jmax + 1):
                    for i2 in range(j):
                        new[j] += comb(j, i2) * mom[i2] * (b ** (j - i2))[:, None] * rho
                mom = new
            out = np.zeros((len(active), L))
            one_minus_a = 1.0 - a
            for n in range(jmax + 1):
                pn = joint[active, n]
                mu = n - nk[active]
                for mu_val in np.unique(mu[(mu >= 0) & (pn > 0)]):
                    rows = np.flatnonzero((mu == mu_val) & (pn > 0))
                    none = one_minus_a[rows] ** mu_val
                    for j in range(1, int(mu_val) + 1):
                        none = none + comb(int(mu_val), j) * one_minus_a[rows] ** (mu_val - j) * (-1) ** j * mom[j][rows]
                    out[rows] += pn[rows, None] * (1.0 - np.clip(none, 0.0, 1.0))
            table[active] = np.maximum(table[active], np.clip(out, 0.0, 1.0))
        table[hit] = 1.0
        self._table = table
        return types, table

    # -- sampling ------------------------------------------------------------------------------------------
    def sample_world(self, rng: np.random.Generator) -> World:
        """One complete current world drawn from the belief: the known objects as known, the rest sampled (types,
        counts, containers, states). The seen objects first, in the seen world's order, then the others in the
        domain's order (class, subclass, type, index)."""
        model, ev, p = self.model, self.evidence, self.model.placement
        objects: dict[str, Obj] = {}
        rank = {t: (ci, si, ti) for ci, cls in enumerate(p.classes)
                for si, (sub, ts) in enumerate(p.hierarchy[cls].items()) for ti, t in enumerate(ts)}
        for loc in model.locations:
            seen_loc = ev.objects.get(loc)
            if seen_loc is None:
                states = sample_states(p, p.types[loc], None, None, rng)
                if loc in ev.opened and "open" in states:
                    states["open"] = ev.opened[loc]
                seen_loc = _new_obj(p, loc, None, None, states)
            objects[loc] = seen_loc
        for name, obj in ev.objects.items():
            if name in objects:
                continue
            if obj is not None:
                objects[name] = obj
                continue
            t = type_of(name)
            if t not in p.types:
                continue
            place = ev.placed.get(name)
            if place is None:
                rel, cont = self._draw_container(t, rng)
            else:
                rel, cont = place.relation, place.container
            start = ev.initial_container.get(name, cont)
            start_rel = model.relation.get((t, type_of(start)), rel) if start is not None else None
            states = sample_states(p, p.types[t], start_rel, start, rng)
            if name in ev.opened and "open" in states:
                states["open"] = ev.opened[name]
            objects[name] = _new_obj(p, name, rel, cont, states)
        for cls, sub, types in model.subclasses:
            sp = self._subs[sub]
            counts = sp.sample(rng)
            for t in types:
                n = model.fixed_count.get(t, counts.get(t, 0))
                for i in range(n):
                    name = f"{t}#{i}"
                    if name in objects:
                        continue
                    rel, cont = self._draw_container(t, rng)
                    objects[name] = _new_obj(p, name, rel, cont, sample_states(p, p.types[t], rel, cont, rng))
        def key(o: Obj):
            r = rank.get(o.type, (len(p.classes), 0, 0))
            return (r, o.index if o.index is not None else -1, o.name)
        # the seen objects keep the order the texts gave them (the episode's order: the listener's reward tables
        # depend on it), the others follow in the domain's order
        seen_names = [n for n, o in ev.objects.items() if o is not None and n in objects]
        rest = sorted((o for n, o in objects.items() if n not in set(seen_names)), key=key)
        ordered = {n: objects[n] for n in seen_names}
        ordered.update((o.name, o) for o in rest)
        return World(ordered, human_at=ev.human_at or p.scene.get("human_start", "floor"),
                     human_holding=ev.human_holding)

    def _draw_container(self, t: str, rng: np.random.Generator) -> tuple[str, str]:
        cum = self._cum.get(t)
        if cum is None:
            cum = self._cum[t] = np.cumsum(self._position(t))
        i = min(int(np.searchsorted(cum, rng.random() * cum[-1], side="right")), len(cum) - 1)
        c = self.model.containers[i]
        rel = self.model.relation.get((t, type_of(c)))
        if rel is None:  # a fallback place outside the type's positions (contradictory evidence)
            rel = "inside" if c in self.model.placement.hierarchy["LOCATION"].get("inside", ()) else "ontop"
        return rel, c

    def sample_worlds(self, n: int, rng: np.random.Generator) -> list[World]:
        return [self.sample_world(rng) for _ in range(n)]


def _new_obj(p: Placement, name: str, relation, container, states: dict) -> Obj:
    info = p.types[type_of(name)]
    return Obj(name=name, cls=info.cls, subclass=info.subclass, type=info.name, abilities=info.abilities,
               relation=relation, container=container, states=states)
