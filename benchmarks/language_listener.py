"""Diagnostics for the language stack on the dev episodes (reads ground truth: never part of an agent).

With the TRUE useful objects A(g) and a reward of 1 for each (a crude stand-in: real rewards come from plan
recognition), how often is the listener's top object in A(m) (``_objects_in_meaning``), per level, for the
prior alone, the literal listener L_0 and the pragmatic listener L_10? Also: parse agreement with the
``utterance`` field, A(u) agreement with ``_objects_in_utterance``, and the time of one `listen` call.

    python3 benchmarks/language_listener.py [--data ../shared/data/hmt-v2-dev] [--limit N] [--repeat 3]
"""
from __future__ import annotations

import argparse
import collections
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.language import WorldFeatures, listen, literal_objects, parse_sentence  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default=str(ROOT.parent / "shared" / "data" / "hmt-v2-dev"))
    ap.add_argument("--limit", type=int, default=0)
    ap.add_argument("--repeat", type=int, default=3, help="time each listen() this many times, keep the best")
    args = ap.parse_args(argv)
    files = sorted(Path(args.data).glob("*.json"))
    if args.limit:
        files = files[:args.limit]
    if not files:
        print(f"no episodes in {args.data}", file=sys.stderr)
        return 2
    hits = collections.defaultdict(lambda: collections.defaultdict(list))
    modes = collections.Counter()
    parse_ok = au_ok = 0
    times, cpu_times, parse_times, sizes = [], [], [], []
    for f in files:
        ep = load_episode(f)
        obs, truth = ep.observation, ep.truth
        t0 = time.perf_counter()
        u = parse_sentence(obs.sentence, obs.world)
        parse_times.append(time.perf_counter() - t0)
        parse_ok += u.to_dict() == truth.utterance[1]
        au_ok += sorted(literal_objects(u, obs.world)) == sorted(truth.in_utterance)
        mixture = [(1.0, {n: 1.0 for n in truth.useful})]
        best = cpu_best = float("inf")
        for _ in range(max(args.repeat, 1)):
            t0, c0 = time.perf_counter(), time.process_time()
            res = listen(u, obs.world, mixture, features=WorldFeatures(obs.world))
            best = min(best, time.perf_counter() - t0)
            cpu_best = min(cpu_best, time.process_time() - c0)
        times.append(best)
        cpu_times.append(cpu_best)
        modes[res.mode] += 1
        sizes.append((res.n_meanings, res.n_utterances))
        meant = set(truth.meant)
        for which in ("prior", "literal", "pragmatic"):
            hits[truth.level][which].append(res.best(which) in meant)
            top = res.top(which)
            hits[truth.level][which + "~"].append(sum(o in meant for o in top) / len(top) if top else 0.0)
    n = len(files)
    print(f"episodes: {n}   parse == utterance: {parse_ok}/{n}   A(u) == _objects_in_utterance: {au_ok}/{n}")
    print(f"listener modes: {dict(modes)}")
    print("top object in A(m), true A(g) with reward 1 each (stand-in rewards); first of ties in world order,")
    print("and in brackets the expectation over a uniform pick among the tied top objects:")
    print(f"  {'level':>5} {'n':>4} {'prior':>16} {'literal':>16} {'pragmatic':>16}")
    for level in sorted(hits):
        h = hits[level]
        cells = [f"{100 * sum(h[w]) / len(h[w]):5.1f}% ({100 * sum(h[w + '~']) / len(h[w]):5.1f}%)"
                 for w in ("prior", "literal", "pragmatic")]
        print(f"  {level:>5} {len(h['prior']):>4} " + " ".join(f"{c:>16}" for c in cells))
    ms = sorted(t * 1e3 for t in times)
    print(f"listen() incl. world features, best of {args.repeat}: median {statistics.median(ms):.2f} ms, "
          f"p90 {ms[int(0.9 * (n - 1))]:.2f} ms, max {ms[-1]:.2f} ms")
    cpu = sorted(t * 1e3 for t in cpu_times)
    print(f"  the same in CPU time (less sensitive to a busy machine): median {statistics.median(cpu):.2f} ms, "
          f"p90 {cpu[int(0.9 * (n - 1))]:.2f} ms, max {cpu[-1]:.2f} ms")
    print(f"parse_sentence: median {statistics.median(parse_times) * 1e3:.3f} ms")
    kept = sorted(s[0] for s in sizes)
    utts = sorted(s[1] for s in sizes)
    print(f"kept meanings: median {statistics.median(kept)}, max {kept[-1]}; "
          f"utterances: median {statistics.median(utts)}, max {utts[-1]}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
