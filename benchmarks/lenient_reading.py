"""How well the lenient fallback reader reads paraphrased sentences (docs/language.md, "Lenient reading").

Two sets, both on the project's own generated episodes (never ../shared data):

- ``para``: our paraphraser's output, ``paraphrase(sentence, random.Random(f"{seed}:{file name}"))`` (the same
  paraphrase `eval --paraphrase SEED` gives) over the episodes of DATA;
- ``hand``: tests/data/hand_paraphrases.json, ~120 paraphrases written by hand (independent of the paraphraser).

For each paraphrase: the strict parser first (as the listener does), the lenient reader if it fails. The
reference is the strict reading of the episode's clean sentence on its current world, compared by A(u):

- right: same A(u); partial: A(u) a strict superset (it read less: every object of the clean A(u) kept);
- excluding: A(u) leaves out an object of the clean A(u); wrong = partial + excluding (any A(u) that differs);
- unread: neither reader gave a reading (the listener then reads "that").

    python3 benchmarks/lenient_reading.py --data /tmp/g21 [--limit 1000] [--seed 1] [--show 10]
"""
from __future__ import annotations

import argparse
import collections
import json
import random
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.language import SentenceError, literal_objects, parse_sentence  # noqa: E402
from symbolic_fiser.language.lenient import read_leniently  # noqa: E402

HAND = ROOT / "tests" / "data" / "hand_paraphrases.json"


def judge(clean: str, said: str, world) -> tuple[str, str, str]:
    """(by: strict|lenient|none, verdict, reading) for one paraphrase."""
    ref = set(literal_objects(parse_sentence(clean, world), world))
    try:
        u, by = parse_sentence(said, world), "strict"
    except SentenceError:
        r = read_leniently(said, world)
        if r is None:
            return "none", "unread", "-"
        u, by = r.utterance, "lenient"
    got = set(literal_objects(u, world))
    verdict = "right" if got == ref else "partial" if got > ref else "excluding"
    return by, verdict, str(u)


def report(name: str, rows: list[tuple[str, str, str, str, str]], show: int) -> None:
    n = len(rows)
    by = collections.Counter(r[0] for r in rows)
    lenient = [r for r in rows if r[0] != "strict"]  # the sentences the strict parser failed on
    v_all = collections.Counter(r[1] for r in rows)
    v_len = collections.Counter(r[1] for r in lenient)
    pct = lambda k, c, m: f"{100 * c[k] / m:5.1f} %" if m else "   - "  # noqa: E731
    print(f"\n{name}: {n} paraphrases; strict parser reads {by['strict']} ({100 * by['strict'] / n:.1f} %), "
          f"the fallback is tried on {len(lenient)}")
    print(f"  {'':24s} {'read':>7s} {'right':>7s} {'partial':>7s} {'exclud.':>7s} {'wrong':>7s} {'unread':>7s}")
    for label, c, m in (("all (strict + lenient)", v_all, n), ("strict failed only", v_len, len(lenient))):
        read = m - c["unread"]
        wrong = collections.Counter({"w": c["partial"] + c["excluding"]})
        print(f"  {label:24s} {100 * read / m if m else 0:5.1f} % {pct('right', c, m)} {pct('partial', c, m)} "
              f"{pct('excluding', c, m)} {pct('w', wrong, m)} {pct('unread', c, m)}")
    bad = [r for r in rows if r[1] in ("excluding", "partial")]
    for r in bad[:show]:
        print(f"    {r[1]:9s} {r[3]!r} (clean {r[4]!r}) read {r[2]}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default="/tmp/g21", help="generated episodes (the project's own; not ../shared)")
    ap.add_argument("--limit", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1, help="paraphrase seed (as eval --paraphrase SEED)")
    ap.add_argument("--hand", default=str(HAND))
    ap.add_argument("--show", type=int, default=10, help="print this many partial/excluding readings per set")
    args = ap.parse_args(argv)
    from symbolic_fiser.language.reranker.paraphrase import paraphrase
    data = Path(args.data)
    files = sorted(data.glob("*.json"))[:args.limit or None]
    if not files:
        print(f"no episodes in {data}", file=sys.stderr)
        return 2
    rows, t_len = [], []
    for f in files:
        obs = load_episode(f).observation
        said = paraphrase(obs.sentence, random.Random(f"{args.seed}:{f.name}"))
        t0 = time.perf_counter()
        by, verdict, reading = judge(obs.sentence, said, obs.world)
        t_len.append(time.perf_counter() - t0)
        rows.append((by, verdict, reading, said, obs.sentence))
    report(f"paraphraser (seed {args.seed}) on {data}", rows, args.show)
    hand = json.loads(Path(args.hand).read_text(encoding="utf-8"))["items"]
    hrows = []
    missing = 0
    for item in hand:
        path = data / item["episode"]
        if not path.exists():
            missing += 1
            continue
        obs = load_episode(path).observation
        if obs.sentence != item["clean"]:
            print(f"{path}: its sentence is not the hand set's clean sentence; is DATA the same set?",
                  file=sys.stderr)
            return 2
        by, verdict, reading = judge(item["clean"], item["paraphrase"], obs.world)
        hrows.append((by, verdict, reading, item["paraphrase"], item["clean"]))
    if hrows:
        report(f"hand set ({args.hand})", hrows, args.show)
    if missing:
        print(f"  ({missing} hand items skipped: their episode is not in {data})")
    t_len.sort()
    print(f"\nstrict + lenient read + A(u) per paraphrase: median {1e3 * t_len[len(t_len) // 2]:.2f} ms, "
          f"max {1e3 * t_len[-1]:.1f} ms")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
