"""The listener's ceiling once the goal is known: the Bayes-optimal choice under the generator's OWN model.

    python3 benchmarks/listener_ceiling.py generate --n 300 --seed S --out DIR --capture CAP.jsonl [--levels 3,4]
    python3 benchmarks/listener_ceiling.py table DIR CAP.jsonl [--agent goal-oracle=GO.jsonl ...] [--misses]
                                                  [--levels 3,4]

`generate` makes episodes exactly as ``symbolic_fiser generate domains/handmethat --kinds all --goals all`` does
(same files, byte for byte: it calls `generation.pipeline.generate_episode` per index; ``--goals`` and ``--kinds``
as generate's) and, for each episode,
records what the generator itself knew when it spoke: per meaning m it could have had in mind, P(m | g) (its own
useful pairs and rewards, `useful.usefulness` / `operators.pair_usefulness` with the generator's own cost,
remaining steps and, on the new goals, its own operator order), S_10(u | m) for the utterance it said, whether
it would have kept the episode with m (the meaning's first object has a robot operator and serves a sub-goal:
`_choose_subgoal` >= 0, re-run with a fixed seed), A(m) as (object, argument) pairs, and whether m is the meaning
it had in mind (bring_me on a v2 goal: that meaning; other paths: every meaning with its A(m)).

`table` turns that into the Bayes-optimal listener told the true goal: P(m | g, u) ∝ P(m | g) S(u | m) [kept],
and the pair most likely to succeed within the demo length (the agents' own `choose_task` rule: in A(m) and no
farther than the expert's plan for a random member), simulated as eval does. Its success per kind × level is
what any listener given the goal can reach on these episodes (it hears the exact utterance, not its text: a
little above the reachable); with ``--agent NAME=FILE`` (eval --out files on DIR) the agents' successes side by
side, and the episodes an agent misses that the ceiling gets (``--misses``). Generated episodes only: it needs
the generator's internals, which a benchmark file does not carry.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from symbolic_fiser.generation import general, pipeline  # noqa: E402
from symbolic_fiser.generation.run import dumps  # noqa: E402
from symbolic_fiser.generation.speech import kind_prior, kind_rsa  # noqa: E402
from symbolic_fiser.generation.useful import relevant_objects  # noqa: E402

DOMAIN = Path(__file__).resolve().parent.parent / "domains" / "handmethat"
#: the v2 dev set's episodes per level (31 / 438 / 170 / 29): the target's level weighting
V2_WEIGHTS = {1: 31, 2: 438, 3: 170, 4: 29}


class Capture:
    """The generator's last calls of the functions wrapped here (the accepted attempt is the last one)."""

    def __init__(self):
        self.reset()

    def reset(self):
        self.path = None  # 'v2' | 'kind' | 'general'
        self.speak = None
        self.choose = None
        self.rewards = None  # v2 bring_me: the useful objects' rewards


CAP = Capture()


def _wrap():
    """Wrap the generator's speaker and sub-goal choosers so that each attempt leaves its inputs in `CAP`. The
    kind paths (v2's `pipeline.attempt_kind`, the general `general.attempt_general`) both speak through
    `general.speak_pair` -> `speech.speak_kind`, then choose the sub-goal; which chooser ran tells the path. The v2
    bring-me path chooses, then speaks through `pipeline.speaker`."""
    p_speaker, p_choose = pipeline.speaker, pipeline._choose_subgoal
    speak_kind, g_choose = general.speak_kind, general._choose_subgoal

    p_meaning_prior = pipeline.meaning_prior

    def meaning_prior(space, rewards, *a, **k):
        CAP.rewards = dict(rewards)
        return p_meaning_prior(space, rewards, *a, **k)

    def speaker(prag, m, rng):
        utt = p_speaker(prag, m, rng)
        CAP.path, CAP.speak = "v2", (prag, m, utt)
        return utt

    def choose_v2(*a, **k):
        CAP.path, CAP.choose = "kind", (a, k)
        return p_choose(*a, **k)

    def speak(kind, world, use, args, rng, *a, **k):
        out = speak_kind(kind, world, use, args, rng, *a, **k)
        CAP.speak = (kind, world, use, tuple(args), out)
        return out

    def choose_general(*a, **k):
        CAP.path, CAP.choose = "general", (a, k)
        return g_choose(*a, **k)

    pipeline.speaker, pipeline._choose_subgoal = speaker, choose_v2
    pipeline.meaning_prior = meaning_prior
    general.speak_kind, general._choose_subgoal = speak, choose_general
    return p_choose, g_choose


def _record_v2(p_choose) -> list:
    prag, m, utt = CAP.speak
    (world, _obj, order, sub_plans, done, _rng, *rest), kw = CAP.choose
    loc_order = rest[0] if rest else kw.get("loc_order")
    space = prag.space
    u = prag.utterances.index(utt)
    S = prag.tables.speaker[:, u]
    scored, _ = relevant_objects(world, order)
    serves: dict = {}
    out = []
    for r, k in enumerate(prag.kept.tolist()):
        if not S[r] > 0:
            continue
        objs = space.objects(k)
        first = objs[0]
        if first not in serves:
            serves[first] = first in scored and p_choose(world, first, order, sub_plans, done,
                                                         np.random.default_rng(0), loc_order) >= 0
        out.append([float(prag.prior[r] * S[r]), bool(serves[first]), [[o, None] for o in objs], k == m])
    return out


def _record_kind(p_choose, g_choose) -> list:
    kind, world, use, args, spoken = CAP.speak
    prior = kind_prior(kind, world, use, args)
    rsa = kind_rsa(kind, prior)
    tables = rsa.tables()
    unsaid = spoken.said_argument is None and kind.unsaid_argument  # bring_me "says" its one argument, None
    said = -1 if unsaid else args.index(spoken.said_argument)
    cols = [c for c in range(len(rsa.u_desc)) if int(rsa.u_arg[c]) == said
            and rsa.utterances.utterance(int(rsa.u_desc[c])) == spoken.utterance]
    if len(cols) != 1:
        raise RuntimeError(f"utterance column not found ({len(cols)} matches)")
    S = tables.speaker[:, cols[0]]
    a, kw = CAP.choose
    serves: dict = {}
    out = []
    space = prior.space
    for k in range(len(prior.p)):
        if not S[k] > 0:
            continue
        arg = args[int(prior.arg[k])]
        objs = space.objects(int(prior.desc[k]))
        op = use.ops.get((objs[0], arg))
        key = (objs[0], arg)
        if key not in serves:
            if op is None:
                serves[key] = False
            elif CAP.path == "kind":  # pipeline._choose_subgoal(world, obj, order, sub_plans, done, rng, loc, after)
                w, _o, order, sub_plans, done, _r, *rest = a
                loc = rest[0] if rest else kw.get("loc_order")
                serves[key] = p_choose(w, op.obj, order, sub_plans, done, np.random.default_rng(0), loc,
                                       after=op.after) >= 0
            else:  # general._choose_subgoal(domain, after, plan, done, rng, budget)
                dom, _after, plan, done, *_ = a
                serves[key] = g_choose(dom, op.after, plan, done, np.random.default_rng(0), None) >= 0
        meant = [(n, arg) for n in objs]
        is_true = tuple(map(tuple, meant)) == tuple(spoken.meant)
        out.append([float(prior.p[k] * S[k]), bool(serves[key]), [list(p) for p in meant], is_true])
    return out


def cmd_generate(args):
    from symbolic_fiser.generation.pipeline import Generator, NoEpisode, file_name, generate_episode
    from symbolic_fiser.generation.goals import goal_ids
    from symbolic_fiser.generation.kinds import load_tasks, parse_goals, parse_kinds
    from symbolic_fiser.logic import load_domain
    tasks = load_tasks(DOMAIN)  # as `generate domains/handmethat --kinds all --goals all`
    gen = Generator.load(DOMAIN, parse_goals(args.goals, goal_ids(load_domain(DOMAIN).goal_space("full")), tasks),
                         kinds=parse_kinds(args.kinds))
    p_choose, g_choose = _wrap()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    done = set()
    cap_path = Path(args.capture)
    if cap_path.exists():
        done = {json.loads(line)["index"] for line in cap_path.open()}
    kept = len(done)
    levels = parse_levels(args.levels)
    with cap_path.open("a") as cap:
        index = 0
        while kept < args.n:
            if index in done:
                index += 1
                continue
            CAP.reset()
            try:
                ep = generate_episode(gen, args.seed, index)
            except NoEpisode:
                index += 1
                continue
            if levels is not None and ep["level"] not in levels:
                index += 1
                continue
            meanings = _record_v2(p_choose) if CAP.path == "v2" else _record_kind(p_choose, g_choose)
            use = CAP.speak[2] if CAP.path != "v2" else None
            table = ([[o, a, float(use.rewards[(o, a)])] for o, a in use.useful] if use is not None else
                     [[o, None, float(r)] for o, r in CAP.rewards.items()])
            name = file_name(ep)
            path = out / name
            tmp = path.with_name(name + ".part")
            tmp.write_text(dumps(ep))
            os.replace(tmp, path)
            cap.write(json.dumps({"index": index, "file": name, "kind": ep["_meaning"][0], "level": ep["level"],
                                  "path": CAP.path, "useful": table,
                                  "meanings": meanings}) + "\n")
            cap.flush()
            kept += 1
            index += 1
            print(f"\r{kept}/{args.n}", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)


class _Result:
    """What `choose_task` reads of a listener result."""

    def __init__(self, kind, pairs, weights, extension):
        from symbolic_fiser.kinds import kind_of
        self.kind = kind_of(kind)
        self.pairs = pairs
        self.meaning_weights = weights
        self.literal_weights = weights
        self.extension = extension
        self.pragmatic = extension.T.astype(np.float64) @ weights


def ceiling_decision(world, kind: str, meanings, use_mask: bool = True):
    """The Bayes-optimal (object, argument) pair and its actions from the captured meanings."""
    from symbolic_fiser.agents.fiser import choose_task
    rows = [(w * (1.0 if (ok or not use_mask) else 0.0), [tuple(p) for p in pairs]) for w, ok, pairs, _ in meanings]
    rows = [(w, ps) for w, ps in rows if w > 0]
    if not rows:
        return None
    index: dict = {}
    for _, ps in rows:
        for p in ps:
            index.setdefault(p, len(index))
    E = np.zeros((len(rows), len(index)), dtype=bool)
    for r, (_, ps) in enumerate(rows):
        E[r, [index[p] for p in ps]] = True
    w = np.array([x for x, _ in rows])
    pick, _ = choose_task(_Result(kind, tuple(index), w / w.sum(), E), world)
    return pick


def parse_levels(text: str | None) -> set[int] | None:
    """"3,4" -> {3, 4}; None or "" -> None (every level)."""
    if not text:
        return None
    out = {int(x) for x in text.split(",") if x.strip()}
    if not out <= {1, 2, 3, 4}:
        raise ValueError(f"levels are 1-4, got {text!r}")
    return out


def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """The Wilson score interval of a success rate k / n (95 % with the default z)."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return float(max(0.0, c - h)), float(min(1.0, c + h))


def cmd_table(args):
    from symbolic_fiser.episode import load_episode
    from symbolic_fiser.evaluation.loop import simulate
    levels = parse_levels(args.levels)
    caps = [c for c in (json.loads(line) for line in open(args.capture)) if levels is None or c["level"] in levels]
    agents = {}
    for spec in args.agent or []:
        name, f = spec.split("=", 1)
        rows = {}
        for line in open(f):
            r = json.loads(line)
            if "file" in r or "episode" in r:
                rows[r.get("file") or r.get("episode")] = r
        agents[name] = rows
    cells = defaultdict(lambda: defaultdict(list))
    misses = defaultdict(list)
    for c in caps:
        path = Path(args.dir) / c["file"]
        if not path.exists():
            continue
        ep = load_episode(path)
        world = ep.observation.world
        res = {}
        for label, mask in (("ceiling", True), ("ceiling-nomask", False)):
            pick = ceiling_decision(world, c["kind"], c["meanings"], mask)
            res[label] = bool(pick is not None and simulate(ep, list(pick[1])).success_at_demo)
        for name, rows in agents.items():
            r = rows.get(c["file"])
            if r is not None:
                res[name] = bool(_success(r))
        for key in (c["kind"], "all"):
            for label, ok in res.items():
                cells[(key, c["level"])][label].append(ok)
                cells[(key, "all")][label].append(ok)
        for name in agents:
            if name in res and res["ceiling"] and not res[name]:
                misses[name].append(c["file"])
    labels = ["ceiling", "ceiling-nomask"] + list(agents)
    print("| kind | level | n | " + " | ".join(labels) + " | ceiling 95 % |")
    print("|---|---|---|" + "---|" * (len(labels) + 1))
    for key in ("bring_me", "move_to", "change_state", "all"):
        for lv in (1, 2, 3, 4, "all"):
            cell = cells.get((key, lv))
            if not cell:
                continue
            n = len(cell["ceiling"])
            vals = [f"{100 * np.mean(cell[lab]):.1f}" if cell.get(lab) else "-" for lab in labels]
            lo, hi = wilson(int(sum(cell["ceiling"])), n)
            print(f"| {key} | {lv} | {n} | " + " | ".join(vals) + f" | {100 * lo:.1f}-{100 * hi:.1f} |")
        have = [lv for lv in (1, 2, 3, 4) if cells.get((key, lv))]
        if have:  # the levels weighted as in the v2 dev set (the target's "weighted" figure)
            z = sum(V2_WEIGHTS[lv] for lv in have)
            vals = [f"{100 * sum(V2_WEIGHTS[lv] * np.mean(cells[(key, lv)][lab]) for lv in have) / z:.1f}"
                    if all(cells[(key, lv)].get(lab) for lv in have) else "-" for lab in labels]
            print(f"| {key} | weighted | - | " + " | ".join(vals) + " | - |")
    if args.misses:
        for name, files in misses.items():
            print(f"\n{name} misses where the ceiling succeeds ({len(files)}):")
            for f in files:
                print("  " + f)


def table_match(ours, theirs: dict, tol: float = 1e-6) -> tuple[float, float]:
    """(mass our mixture `ours` = [(weight, {pair: reward})] puts on the generator's table `theirs`: the same
    useful pairs and rewards; mass on its useful pairs alone)."""
    same = useful = 0.0
    for w, t in ours:
        if set(t) == set(theirs):
            useful += w
            if all(abs(t[p] - theirs[p]) <= tol for p in t):
                same += w
    return same, useful


def general_captures(capture: str, folder: str, levels: set[int] | None):
    """(capture, episode path) of the captured episodes of the general path (a template scored with h_FF) at
    `levels` (None: all) whose file is in `folder`."""
    for line in open(capture):
        c = json.loads(line)
        if c["path"] != "general" or (levels is not None and c["level"] not in levels):
            continue
        path = Path(folder) / c["file"]
        if path.exists():
            yield c, path


def cmd_tables(args):
    """Per episode of the general path (a template scored with h_FF): the mass goal-oracle's table mixture
    (`agents.fiser.goal_tables`, `--samples` orders) puts on the generator's own table, per kind and level."""
    from symbolic_fiser.agents import registry
    from symbolic_fiser.episode import load_episode
    levels = parse_levels(args.levels)
    agent = registry.get("goal-oracle", goal_space="full")
    agent.table_samples = args.samples
    if args.no_evidence:
        agent.plan_config = dict(agent.plan_config, order_evidence=False)
    cells = defaultdict(list)
    rows = []
    for c, path in general_captures(args.capture, args.dir, levels):
        ep = load_episode(path)
        goal, post = agent._true_goal(ep.observation, ep.truth)
        theirs = {(o, a): float(r) for o, a, r in c["useful"]}
        same, useful = table_match(agent.tables(post, goal, c["kind"]), theirs)
        rows.append({"file": c["file"], "kind": c["kind"], "level": c["level"], "same": same, "useful": useful})
        for key in ((c["kind"], c["level"]), (c["kind"], "all"), ("all", "all")):
            cells[key].append((same, useful))
    if args.out:
        with open(args.out, "w") as f:
            for r in rows:
                f.write(json.dumps(r) + "\n")
    print("| kind | level | n | mass on the generator's table | on its useful set | table drawn (mass > 0) |")
    print("|---|---|---|---|---|---|")
    for key in sorted(cells, key=str):
        v = np.asarray(cells[key])
        print(f"| {key[0]} | {key[1]} | {len(v)} | {v[:, 0].mean():.3f} | {v[:, 1].mean():.3f} | "
              f"{(v[:, 0] > 0).mean():.3f} |")


def cmd_marginal(args):
    """The ceiling with the operator order unknown (templates scored with h_FF, the general path): the
    generator's own model (its world, remaining steps, branch, speaker) under `--ranks` operator orders drawn as
    it draws them, P(m | g, u) ∝ Σ_rank P(m | g, rank) S_rank(u | m) (no acceptance test), the agents' decision
    rule. Its gap to `ceiling` is what not knowing the order costs a listener that knows everything else."""
    from symbolic_fiser.episode import load_episode
    from symbolic_fiser.evaluation.loop import simulate
    from symbolic_fiser.generation.goals import goal_ids
    from symbolic_fiser.generation.kinds import load_tasks, parse_goals, parse_kinds
    from symbolic_fiser.generation.operators import pair_usefulness, relevance
    from symbolic_fiser.generation.pipeline import Generator, generate_episode
    from symbolic_fiser.logic import load_domain
    from symbolic_fiser.planning.human_strips import HumanDomain
    tasks = load_tasks(DOMAIN)
    gen = Generator.load(DOMAIN, parse_goals(args.goals, goal_ids(load_domain(DOMAIN).goal_space("full")), tasks),
                         kinds=parse_kinds(args.kinds))
    _wrap()
    seen = {}
    g_domain, g_use = general.HumanDomain, general.pair_usefulness

    def domain(world, subgoals, **k):
        if "extra" in k:
            seen["subgoals"], seen["rank"] = tuple(subgoals), k.get("rank")
        return g_domain(world, subgoals, **k)

    def usefulness(kind, world, subgoals, remaining, *a, **k):
        seen["remaining"] = remaining
        return g_use(kind, world, subgoals, remaining, *a, **k)
    general.HumanDomain, general.pair_usefulness = domain, usefulness
    levels = parse_levels(args.levels)
    cells = defaultdict(lambda: defaultdict(list))
    for c, path in general_captures(args.capture, args.dir, levels):
        CAP.reset()
        generate_episode(gen, args.seed, c["index"])
        kind, world, _use, kargs, spoken = CAP.speak
        subgoals, remaining = seen["subgoals"], seen["remaining"]
        extra = relevance(world, subgoals, tasks).movable if kind.argument == "none" else ()
        unsaid = spoken.said_argument is None and kind.unsaid_argument
        said = -1 if unsaid else kargs.index(spoken.said_argument)
        names = [o.name for o in world]
        rng = np.random.default_rng(0)
        rows: dict = {}
        n_ranks = max(1, args.ranks)
        for _ in range(n_ranks):
            rank = {names[i]: r for r, i in enumerate(rng.permutation(len(names)))}
            if args.ranks == 0:  # the check: the generator's own order (= the ceiling without acceptance test)
                rank = seen["rank"]
            cost = HumanDomain(world, subgoals, extra=extra, rank=rank, branch="final").ff_from(world)
            use = pair_usefulness(kind, world, subgoals, remaining, tasks, cost=cost)
            prior = kind_prior(kind, world, use, kargs)
            if prior is None:
                continue
            rsa = kind_rsa(kind, prior)
            cols = [k for k in range(len(rsa.u_desc)) if int(rsa.u_arg[k]) == said
                    and rsa.utterances.utterance(int(rsa.u_desc[k])) == spoken.utterance]
            if len(cols) != 1:
                continue  # this order's speaker cannot say it
            S = rsa.tables().speaker[:, cols[0]]
            for k in np.flatnonzero(S > 0):
                arg = kargs[int(prior.arg[k])]
                pairs = tuple((n, arg) for n in prior.space.objects(int(prior.desc[k])))
                rows[pairs] = rows.get(pairs, 0.0) + float(prior.p[k] * S[k]) / n_ranks
        ep = load_episode(path)
        meanings = [[w, True, [list(p) for p in ps], False] for ps, w in rows.items()]
        pick = ceiling_decision(ep.observation.world, c["kind"], meanings, False) if meanings else None
        ok = bool(pick is not None and simulate(ep, list(pick[1])).success_at_demo)
        for key in (c["kind"], "all"):
            cells[(key, c["level"])]["marginal"].append(ok)
            cells[(key, "all")]["marginal"].append(ok)
        print(f"\r{sum(len(v['marginal']) for k, v in cells.items() if k[0] == 'all' and k[1] == 'all')}",
              end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    print("| kind | level | n | ceiling, order unknown | 95 % |")
    print("|---|---|---|---|---|")
    for key in ("bring_me", "move_to", "change_state", "all"):
        for lv in (1, 2, 3, 4, "all"):
            v = cells.get((key, lv), {}).get("marginal")
            if v:
                lo, hi = wilson(int(sum(v)), len(v))
                print(f"| {key} | {lv} | {len(v)} | {100 * np.mean(v):.1f} | {100 * lo:.1f}-{100 * hi:.1f} |")


def _success(r):
    for k in ("success_at_demo",):
        if k in r:
            return r[k]
        if "metrics" in r and k in r["metrics"]:
            return r["metrics"][k]
    raise KeyError("success_at_demo")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser("generate")
    g.add_argument("--n", type=int, default=300)
    g.add_argument("--seed", type=int, required=True)
    g.add_argument("--out", required=True)
    g.add_argument("--capture", required=True)
    g.add_argument("--levels", help="keep only episodes of these levels, e.g. 3,4")
    g.add_argument("--goals", default="all", help="as `generate --goals` (default all)")
    g.add_argument("--kinds", default="all", help="as `generate --kinds` (default all)")
    g.set_defaults(fn=cmd_generate)
    t = sub.add_parser("table")
    t.add_argument("dir")
    t.add_argument("capture")
    t.add_argument("--agent", action="append")
    t.add_argument("--misses", action="store_true")
    t.add_argument("--levels", help="read only episodes of these levels, e.g. 3,4")
    t.set_defaults(fn=cmd_table)
    m = sub.add_parser("tables", help="the mass goal-oracle's tables put on the generator's own")
    m.add_argument("dir")
    m.add_argument("capture")
    m.add_argument("--samples", type=int, default=8)
    m.add_argument("--levels")
    m.add_argument("--no-evidence", action="store_true", help="the config's order evidence off")
    m.add_argument("--out")
    m.set_defaults(fn=cmd_tables)
    q = sub.add_parser("marginal", help="the ceiling with the operator order unknown (h_FF templates)")
    q.add_argument("dir")
    q.add_argument("capture")
    q.add_argument("--seed", type=int, required=True, help="the seed the capture was generated with")
    q.add_argument("--ranks", type=int, default=16, help="orders drawn; 0: the generator's own (a check)")
    q.add_argument("--goals", default="all")
    q.add_argument("--kinds", default="all")
    q.add_argument("--levels")
    q.set_defaults(fn=cmd_marginal)
    args = ap.parse_args(argv)
    args.fn(args)


if __name__ == "__main__":
    main()
