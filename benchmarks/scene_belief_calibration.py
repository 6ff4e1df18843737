"""How well calibrated the scene belief is: P(a thing of type T rests at location L) against where things are.

    python3 benchmarks/scene_belief_calibration.py PATH [--visits 0 2 4 8 15] [--limit N] [--seed S] [--json F]

PATH: a folder of episodes (generated: ``python -m symbolic_fiser generate domains/handmethat --n 500 --seed S
--out DIR``). For each episode the robot's view is made from the episode's current world (`belief.partial_view`):
the start (the floor only) and, for each k of `--visits`, after standing at k locations drawn at random (the floor
always seen), in two modes: ``look`` (closed things stay closed) and ``open`` (every closed location and
receptacle at the places visited, the floor included, opened). The belief is built from that view and the
episode's human actions (`SceneBelief.from_view`); every (type, location) pair of the domain is one prediction.

Printed per view: Brier score of the belief, of the unconditioned scene prior, and of `seen+prior` (the prior
with each pair the view settles set to 0 or 1: a type seen at L is 1; at a location whose whole contents, and
its receptacles' contents, were seen, 0); the same on the pairs the belief leaves open (0 < p < 1); then the
reliability table (bins of predicted P: pairs, mean predicted, observed frequency) and its expected calibration
error. Implied names, objects that must exist but that the robot has not seen (``notebook#0`` when ``notebook#2``
was seen): their number and the mean P the belief gives their true location. The script reads the truth to score; the belief
never sees it.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from symbolic_fiser.belief import SceneBelief, SceneModel, partial_view  # noqa: E402
from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.world import World  # noqa: E402

EDGES = (0.0, 1e-9, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 1.0 - 1e-9, 1.0 + 1e-9)


def truth_table(world: World, types, locations) -> np.ndarray:
    ti = {t: i for i, t in enumerate(types)}
    li = {loc: i for i, loc in enumerate(locations)}
    out = np.zeros((len(types), len(locations)), dtype=bool)
    for o in world:
        if o.is_location or o.type not in ti:
            continue
        r = world.location_of(o.name)
        if r is not None:
            out[ti[o.type], li[r]] = True
    return out


def view_for(world: World, k: int, mode: str, rng: np.random.Generator):
    places = [loc for loc in world.locations if loc != "floor"]
    visited = ["floor"] + list(rng.choice(places, size=min(k, len(places)), replace=False)) if k else ["floor"]
    opened = []
    if mode == "open" and k:
        for place in visited:
            if world[place].openable and not world[place].is_open:
                opened.append(place)
            for name in world.contents(place):
                o = world[name]
                if o.is_receptacle and o.openable and not o.is_open:
                    opened.append(name)
    return partial_view(world, visited, opened)


def seen_plus_prior(prior: np.ndarray, ws: World, seen: frozenset, types, locations) -> np.ndarray:
    out = prior.copy()
    for i, loc in enumerate(locations):
        if loc in seen and all(r in seen for r in ws.contents(loc) if ws[r].is_receptacle):
            out[:, i] = 0.0
    known = truth_table(ws, types, locations)
    out[known] = 1.0
    return out


class Tally:
    def __init__(self):
        self.n = 0
        self.brier = {"belief": 0.0, "prior": 0.0, "seen+prior": 0.0}
        self.open_n = 0
        self.open_brier = {"belief": 0.0, "prior": 0.0, "seen+prior": 0.0}
        nb = len(EDGES) - 1
        self.bin_n = np.zeros(nb)
        self.bin_p = np.zeros(nb)
        self.bin_y = np.zeros(nb)
        self.named = 0
        self.named_p = 0.0
        self.seconds = 0.0
        self.views = 0

    def add(self, preds: dict, y: np.ndarray):
        p = preds["belief"]
        yf = y.astype(float)
        self.n += y.size
        open_ = (p > 0) & (p < 1)
        self.open_n += int(open_.sum())
        for key, q in preds.items():
            self.brier[key] += float(((q - yf) ** 2).sum())
            self.open_brier[key] += float(((q[open_] - yf[open_]) ** 2).sum())
        b = np.clip(np.searchsorted(EDGES, p.ravel(), side="right") - 1, 0, len(EDGES) - 2)
        self.bin_n += np.bincount(b, minlength=len(EDGES) - 1)
        self.bin_p += np.bincount(b, weights=p.ravel(), minlength=len(EDGES) - 1)
        self.bin_y += np.bincount(b, weights=yf.ravel(), minlength=len(EDGES) - 1)

    def summary(self) -> dict:
        nz = self.bin_n > 0
        ece = float((np.abs(self.bin_p[nz] - self.bin_y[nz])).sum() / self.n)
        return {
            "pairs": self.n, "views": self.views,
            "brier": {k: v / self.n for k, v in self.brier.items()},
            "open_pairs": self.open_n,
            "open_brier": {k: (v / self.open_n if self.open_n else 0.0) for k, v in self.open_brier.items()},
            "ece": ece,
            "bins": [{"lo": EDGES[i], "hi": EDGES[i + 1], "n": int(self.bin_n[i]),
                      "mean_p": float(self.bin_p[i] / self.bin_n[i]), "freq": float(self.bin_y[i] / self.bin_n[i])}
                     for i in range(len(EDGES) - 1) if self.bin_n[i]],
            "named_unseen": self.named,
            "named_p_true": self.named_p / self.named if self.named else None,
            "ms_per_belief": 1000 * self.seconds / max(self.views, 1),
        }


def bin_label(lo: float, hi: float) -> str:
    if hi <= 1e-9 + 1e-12:
        return "0"
    if lo >= 1.0 - 1e-9 - 1e-12:
        return "1"
    lo_s = "0+" if lo < 1e-6 else f"{lo:.2f}"
    hi_s = "1-" if hi > 1 - 1e-6 else f"{hi:.2f}"
    return f"[{lo_s}, {hi_s})"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("path")
    ap.add_argument("--visits", type=int, nargs="+", default=[0, 2, 4, 8, 15])
    ap.add_argument("--limit", type=int, default=None)
    ap.add_argument("--seed", type=int, default=0, help="seed of the random visits")
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    files = sorted(Path(args.path).glob("*.json"))
    if args.limit:
        files = files[:args.limit]
    if not files:
        print(f"{args.path}: no episode files", file=sys.stderr)
        return 2
    model = SceneModel.load()
    views = [(0, "look")] + [(k, m) for k in args.visits if k > 0 for m in ("look", "open")]
    tallies = {v: Tally() for v in views}
    prior_table = None
    for ei, f in enumerate(files):
        ep = load_episode(f)
        world, actions = ep.observation.world, ep.observation.actions
        if prior_table is None:
            empty = World({o.name: o for o in world if o.is_location}, human_at="floor")
            types, prior_table = SceneBelief(model, _evidence(empty)).type_table()
        y = truth_table(world, types, model.locations)
        for k, mode in views:
            rng = np.random.default_rng(np.random.SeedSequence([args.seed, ei, k]))
            ws, seen = view_for(world, k, mode, rng)
            t0 = time.perf_counter()
            belief = SceneBelief.from_view(ws, seen, actions, model)
            _, table = belief.type_table()
            tally = tallies[(k, mode)]
            tally.seconds += time.perf_counter() - t0
            tally.views += 1
            tally.add({"belief": table, "prior": prior_table,
                       "seen+prior": seen_plus_prior(prior_table, ws, seen, types, model.locations)}, y)
            li = {loc: i for i, loc in enumerate(model.locations)}
            for name in belief.implied_names():
                r = world.location_of(name)
                tally.named += 1
                tally.named_p += float(belief.p_object_at(name)[li[r]]) if r in li else 0.0
    out = {f"{k}-{m}": tallies[(k, m)].summary() for k, m in views}
    print(f"{len(files)} episodes from {args.path}; (type, location) pairs: {len(types)} x {len(model.locations)}")
    print()
    print("| view | Brier: belief | prior | seen+prior | open pairs / view | Brier on them: belief | prior | ECE |"
          " implied names | P(true location) | ms / belief |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for (k, m) in views:
        s = out[f"{k}-{m}"]
        name = "start (floor)" if k == 0 else f"{k} visits, {m}"
        npt = "–" if s["named_p_true"] is None else f"{s['named_p_true']:.3f}"
        print(f"| {name} | {s['brier']['belief']:.5f} | {s['brier']['prior']:.5f} | {s['brier']['seen+prior']:.5f} |"
              f" {s['open_pairs'] / s['views']:.0f} | {s['open_brier']['belief']:.4f} | {s['open_brier']['prior']:.4f} |"
              f" {s['ece']:.5f} | {s['named_unseen']} | {npt} |"
              f" {s['ms_per_belief']:.1f} |")
    for (k, m) in views:
        s = out[f"{k}-{m}"]
        print()
        print(f"reliability, {'start (floor)' if k == 0 else f'{k} visits, {m}'}:")
        print("| predicted | pairs | mean predicted | observed |")
        print("|---|---|---|---|")
        for b in s["bins"]:
            print(f"| {bin_label(b['lo'], b['hi'])} | {b['n']} | {b['mean_p']:.4f} | {b['freq']:.4f} |")
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1))
    return 0


def _evidence(world_seen: World):
    from symbolic_fiser.belief import Evidence
    return Evidence.build(world_seen, frozenset())


if __name__ == "__main__":
    sys.exit(main())
