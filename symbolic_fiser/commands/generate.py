"""`symbolic-fiser generate DOMAIN --n N --seed S --out DIR [--kinds KINDS] [--goals IDS] [--levels 1,2,3,4]
[--jobs J] [--compare DEV] [--plain-heuristic]`: the project's own HandMeThat episodes (spec sections 5 and 10).
The run cycles through every (kind, goal) pair: every goal of the first kind, then of the next, as the
benchmark's generator cycles its goals for one --quest_type."""
from __future__ import annotations

import sys
import time


def _ints(text: str) -> list[int]:
    try:
        return [int(x) for x in text.replace(" ", "").split(",") if x]
    except ValueError:
        raise SystemExit(f"expected comma-separated integers, got {text!r}") from None


def register(subparsers) -> None:
    p = subparsers.add_parser("generate", help="generate HandMeThat v2 episodes (the project's own generator)",
                              description=__doc__)
    p.add_argument("domain", help="domain folder (e.g. domains/handmethat)")
    p.add_argument("--n", type=int, required=True, help="number of episodes")
    p.add_argument("--seed", type=int, default=0, help="base seed (episode i uses (seed, i))")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--kinds", default=None,
                   help="instruction kinds, comma-separated: bring_me, move_to, change_state, or all "
                        "(default: bring_me)")
    p.add_argument("--goals", default=None,
                   help="goal template ids to cycle through: 0,4,15 or ranges 30-36, all (every template of the "
                        "domain: 69), or a goal set of the domain's generation.json (v2, benchmark) "
                        "(default: the domain's default goal space, v2)")
    p.add_argument("--levels", type=_ints, default=None, help="keep sampling until N episodes of these levels")
    p.add_argument("--jobs", type=int, default=1, help="worker processes (output does not depend on it)")
    p.add_argument("--compare", metavar="DEV", default=None,
                   help="afterwards print the fidelity table against this folder of episodes")
    p.add_argument("--plain-heuristic", action="store_true",
                   help="the human plans with the plain relaxed cost, without the benchmark's heuristic quirks")
    p.add_argument("--fixed-order", type=int, metavar="KEY", default=None,
                   help="one location order for the heuristic quirks over the whole run (keyed by KEY), as one "
                        "process of the benchmark's generator has; default: a random order per episode")
    p.add_argument("--resume", action="store_true",
                   help="go on with an interrupted run into the same --out: episodes already there (named by goal "
                        "and task index, each depending only on (seed, index)) are not made again")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=run)


def run(args) -> int:
    from pathlib import Path

    from ..generation.run import generate_to

    if args.n < 0:
        print("--n must be >= 0", file=sys.stderr)
        return 2
    if not Path(args.domain).is_dir() or not (Path(args.domain) / "placement.json").is_file():
        print(f"{args.domain}: not a domain folder with placement.json (see scripts/convert_placement.py)",
              file=sys.stderr)
        return 2
    if args.levels and not set(args.levels) <= {1, 2, 3, 4}:
        print(f"--levels: levels are 1..4, got {args.levels}", file=sys.stderr)
        return 2

    from ..generation.kinds import load_tasks, parse_goals, parse_kinds
    from ..generation.goals import goal_ids
    from ..logic import load_domain
    try:
        tasks = load_tasks(args.domain)
        kinds = parse_kinds(args.kinds)
        goals = parse_goals(args.goals, goal_ids(load_domain(args.domain).goal_space("full")), tasks)
    except ValueError as e:
        print(f"generate: {e}", file=sys.stderr)
        return 2

    def progress(k, n):
        if not args.quiet and sys.stderr.isatty():
            print(f"\rgenerated {k}/{n}", end="", file=sys.stderr, flush=True)

    try:
        from ..generation.pipeline import Generator
        gen = Generator.load(args.domain, goals, kinds=kinds)
    except (ValueError, RuntimeError) as e:
        print(f"generate: {e}", file=sys.stderr)
        return 1
    if gen.impossible and not args.quiet:
        left = ", ".join(f"{k} {g}" for k, g in gen.impossible)
        print(f"generate: leaving out pairs the benchmark cannot pose (change_state needs a state a robot verb sets "
              f"on a movable object): {left}", file=sys.stderr)
    t0 = time.perf_counter()
    failures: list = []
    try:
        written, skipped = generate_to(args.domain, args.n, args.seed, args.out, goals, args.levels, args.jobs,
                                       progress, quirks=not args.plain_heuristic, order_key=args.fixed_order,
                                       resume=args.resume, kinds=kinds, failures=failures)
    except (ValueError, RuntimeError) as e:
        print(f"\ngenerate: {e}", file=sys.stderr)
        return 1
    dt = time.perf_counter() - t0
    if failures:
        if sys.stderr.isatty() and not args.quiet:
            print(file=sys.stderr)
        from collections import Counter
        per = Counter((e.kind, e.goal) for e in failures)
        left = ", ".join(f"{k} {g} ({c}x)" for (k, g), c in sorted(per.items()))
        print(f"generate: {len(failures)} indices gave no episode and were left out: {left}", file=sys.stderr)
    if not args.quiet:
        if sys.stderr.isatty():
            print(file=sys.stderr)
        again = f" ({skipped} already there)" if skipped else ""
        print(f"wrote {written} episodes to {args.out}{again} in {dt:.1f} s "
              f"({dt / max(written, 1):.3f} s per episode, {args.jobs} job(s))")
    if args.compare:
        from ..generation.fidelity import compare_folders, compare_kinds
        print(compare_folders(args.out, args.compare))
        print(compare_kinds(args.out, args.compare))
    return 0
