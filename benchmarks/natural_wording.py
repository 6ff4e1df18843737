"""Natural wording (issue #14): how the default reading path reads hand-written rewordings, and how much of the
agent's clean success it keeps (docs/language.md, "Natural wording").

The hand sets: tests/data/hand_paraphrases.json (120 rewordings of /tmp/g21 episodes, `generate domains/handmethat
--n 1000 --seed 21`) and tests/data/hand_natural.json (220: set 'gen-1414' on `generate domains/handmethat --n 400
--seed 1414 --levels 2,3`, set 'dev' on the benchmark's dev episodes). For each rewording:

- reading: the path `listener.read_sentence` (grammar, then the fallback reader, then "that"; `--reader strict`:
  the grammar only, as `fiser-strict`) against the grammar's reading of the clean sentence on the episode's
  current world, by A(u): same | wider (a strict superset: it read less) | narrower (leaves out an object of the
  clean A(u)); 'read by' says which reader read it;
- success: the agent (default `fiser`) on the episode with the clean sentence and with the rewording, success
  within the demo length (as `eval`); "kept" = success with the rewording / success with the clean sentence.

    python3 benchmarks/natural_wording.py [--g21 /tmp/g21] [--gen /tmp/g1414] [--dev DEV] [--agent fiser]
        [--reader default|strict] [--no-agent] [--show 20] [--sets g21,gen-1414,dev]
"""
from __future__ import annotations

import argparse
import collections
import dataclasses
import json
import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.language import literal_objects, parse_sentence  # noqa: E402
from symbolic_fiser.language.listener import read_sentence  # noqa: E402

DATA = ROOT / "tests" / "data"


def items(args) -> list[dict]:
    """Every hand item with its set name and episode path (sets whose folder is missing are left out)."""
    shared = os.environ.get("SYMBOLIC_FISER_SHARED", str(ROOT.parent / "shared"))
    folders = {"g21": args.g21, "gen-1414": args.gen, "dev": args.dev or str(Path(shared) / "data" / "hmt-v2-dev")}
    out = []
    for it in json.loads((DATA / "hand_paraphrases.json").read_text(encoding="utf-8"))["items"]:
        out.append(dict(it, set="g21", phenomena=it.get("phenomena", ["v1 (unlabelled)"])))
    out += json.loads((DATA / "hand_natural.json").read_text(encoding="utf-8"))["items"]
    wanted = set(args.sets.split(","))
    kept = []
    for it in out:
        if it["set"] not in wanted:
            continue
        path = Path(folders[it["set"]]) / it["episode"]
        if path.exists():
            kept.append(dict(it, path=path))
    return kept


def verdict(clean_au: set, got_au: set) -> str:
    return "same" if got_au == clean_au else "wider" if got_au > clean_au else "narrower"


def success(agent, episode) -> bool:
    from symbolic_fiser.evaluation.loop import decide, simulate
    decision = decide(agent, episode)
    return simulate(episode, list(decision.actions)).success_at_demo


def pct(a: int, b: int) -> str:
    return f"{100 * a / b:5.1f}" if b else "    -"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--g21", default="/tmp/g21")
    ap.add_argument("--gen", default="/tmp/g1414")
    ap.add_argument("--dev")
    ap.add_argument("--sets", default="g21,gen-1414,dev")
    ap.add_argument("--agent", default="fiser")
    ap.add_argument("--reader", choices=("default", "strict"), default="default")
    ap.add_argument("--no-agent", action="store_true", help="readings only")
    ap.add_argument("--show", type=int, default=20, help="list this many readings that differ")
    args = ap.parse_args(argv)
    todo = items(args)
    if not todo:
        print("no hand items found (are the episode folders there?)", file=sys.stderr)
        return 2
    agent = None
    if not args.no_agent:
        from symbolic_fiser.agents.registry import get
        agent = get(args.agent)
    lenient = None if args.reader == "default" else False
    rows, times = [], []
    for it in todo:
        ep = load_episode(it["path"])
        world = ep.observation.world
        if "clean" not in it:  # dev items: the clean sentence is the episode's own (not kept in the project)
            it = dict(it, clean=ep.observation.sentence)
        if ep.observation.sentence != it["clean"]:
            print(f"{it['path']}: its sentence is not the hand item's clean sentence", file=sys.stderr)
            return 2
        clean_au = set(literal_objects(parse_sentence(it["clean"], world), world))
        t0 = time.perf_counter()
        u, error, reading = read_sentence(it["paraphrase"], world, lenient)
        times.append(time.perf_counter() - t0)
        by = "grammar" if error is None else "fallback" if reading is not None else "none"
        row = {"item": dict(it, level=ep.truth.level), "by": by, "reading": str(u), "verdict": verdict(clean_au, set(literal_objects(u, world))),
               "skipped": list(reading.skipped) if reading is not None else []}
        if agent is not None:
            said = dataclasses.replace(ep, observation=dataclasses.replace(ep.observation,
                                                                          sentence=it["paraphrase"]))
            row["clean_ok"], row["said_ok"] = success(agent, ep), success(agent, said)
        rows.append(row)

    def table(title, key):
        groups = collections.defaultdict(list)
        for r in rows:
            for k in key(r):
                groups[k].append(r)
        print(f"\n{title}")
        head = f"  {'':22s} {'n':>4s} {'same':>6s} {'wider':>6s} {'narrow':>6s} {'unread':>6s}"
        if agent is not None:
            head += f" {'clean':>6s} {'said':>6s} {'kept':>6s}"
        print(head)
        for k in sorted(groups, key=str):
            rs = groups[k]
            n = len(rs)
            c = collections.Counter(r["verdict"] for r in rs)
            line = (f"  {str(k):22s} {n:4d} {pct(c['same'], n)} {pct(c['wider'], n)} {pct(c['narrower'], n)} "
                    f"{pct(sum(r['by'] == 'none' for r in rs), n)}")
            if agent is not None:
                cs, ss = sum(r["clean_ok"] for r in rs), sum(r["said_ok"] for r in rs)
                line += f" {pct(cs, n)} {pct(ss, n)} {pct(ss, cs)}"
            print(line)

    print(f"reader: {args.reader}; agent: {args.agent if agent else '-'}; {len(rows)} hand rewordings")
    table("by set (% of rewordings; clean / said = success within the demo length; kept = said / clean)",
          lambda r: [r["item"]["set"], "all"])
    table("by level", lambda r: [f"level {r['item'].get('level') or '?'}", "all"])
    table("by phenomenon (a rewording counts under each of its labels)", lambda r: r["item"]["phenomena"])
    by = collections.Counter(r["by"] for r in rows)
    print(f"\nread by: grammar {by['grammar']}, fallback {by['fallback']}, none (read as 'that') {by['none']}")
    skipped = collections.Counter(w for r in rows for w in r["skipped"])
    print("words not understood (skipped): " + (", ".join(f"{w} ×{n}" for w, n in skipped.most_common(30))
                                                 or "none"))
    shown = [r for r in rows if r["verdict"] != "same"][:args.show]
    for r in shown:
        it = r["item"]
        extra = f" success clean {int(r['clean_ok'])} said {int(r['said_ok'])}" if agent is not None else ""
        print(f"  {r['verdict']:8s} [{it['set']}] {it['paraphrase']!r} (clean {it['clean']!r}) read {r['reading']} "
              f"by {r['by']}{extra}")
    times.sort()
    print(f"\nreading a sentence ({args.reader} path, incl. the grammar's attempt): median "
          f"{1e3 * statistics.median(times):.3f} ms, p90 {1e3 * times[int(0.9 * len(times))]:.3f} ms, "
          f"max {1e3 * times[-1]:.2f} ms")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
