"""`symbolic-fiser goals ...`: list, show, ground and check the goal templates of a domain."""
from __future__ import annotations

import json
import statistics
import sys
from collections import Counter
from pathlib import Path


def register(subparsers) -> None:
    p = subparsers.add_parser("goals", help="the goal templates: list, show, ground on an episode, check",
                              description="Goal templates of a domain (default: the packaged HandMeThat domain).")
    p.add_argument("--domain", default=None, help="a domain folder (default: HandMeThat)")
    p.add_argument("--space", default=None,
                   help="the goal space (HandMeThat: v2, the default, or full: all 69 templates)")
    sub = p.add_subparsers(dest="goals_command", metavar="ACTION")
    sub.required = True

    s = sub.add_parser("list", help="every template: id, name, number of sub-goals")
    s.set_defaults(func=cmd_list)

    s = sub.add_parser("show", help="one template in the goal language, and its sub-goal shapes")
    s.add_argument("id", type=int)
    s.set_defaults(func=cmd_show)

    s = sub.add_parser("ground", help="every grounded goal on an episode's current world")
    s.add_argument("episode")
    s.add_argument("--template", type=int, default=None, help="only this template id")
    s.add_argument("--json", action="store_true", help="print JSON lines instead of text")
    s.set_defaults(func=cmd_ground)

    s = sub.add_parser("check", help="is each episode's true goal (_goal) among its groundings?")
    s.add_argument("paths", nargs="+", help="episode files or folders")
    s.add_argument("--json", dest="json_out", default=None, help="write the summary JSON here")
    s.set_defaults(func=cmd_check)


def _domain(args):
    from ..logic import GoalSyntaxError, load_domain
    try:
        return load_domain(args.domain, space=getattr(args, "space", None))
    except KeyError as e:  # an unknown goal space: report it as the other domain errors
        raise GoalSyntaxError(e.args[0], source=str(args.domain or "HandMeThat domain")) from None


def _fail(e) -> int:
    print(f"error: {e}", file=sys.stderr)
    return 1


def cmd_list(args) -> int:
    from ..logic import GoalSyntaxError
    try:
        domain = _domain(args)
    except GoalSyntaxError as e:
        return _fail(e)
    print(f"{'id':>3}  {'sub-goals':>9}  name")
    for t in domain.templates:
        print(f"{t.id:>3}  {len(domain.patterns[t.id]):>9}  {t.name}")
    print(f"{len(domain.templates)} templates in {domain.path}")
    return 0


def _pattern_text(p) -> str:
    from ..logic.formula import Slot
    from ..logic.printer import format_category, format_term
    from ..logic.subgoal import state_text

    def name(x):
        return format_category(x) if isinstance(x, Slot) else x if isinstance(x, str) else format_term(x)

    subject = name(p.subject) + (f" [{state_text(p.subject_states)}]" if p.subject_states else "")
    if p.relation is None:
        return f"{p.quantifier} {subject}"
    if p.target is None:
        target = f"some {name(p.target_type)}" + (" each" if p.target_each else "")
    else:
        target = format_term(p.target)
    target += (f" [{state_text(p.target_states)}]" if p.target_states else "") + (
        " (closed)" if p.target_closed else "")
    return f"{p.quantifier} {subject} {p.relation} {target}"


def cmd_show(args) -> int:
    from ..logic import GoalSyntaxError, format_template
    try:
        domain = _domain(args)
        t = domain.template(args.id)
    except (GoalSyntaxError, KeyError) as e:
        return _fail(e.args[0] if isinstance(e, KeyError) else e)
    print(format_template(t), end="")
    print("sub-goals:")
    for p in domain.patterns[t.id]:
        print("  " + _pattern_text(p))
    return 0


def cmd_ground(args) -> int:
    from ..episode import EpisodeError, load_episode
    from ..logic import GoalSyntaxError, ground, ground_all
    try:
        domain = _domain(args)
        episode = load_episode(args.episode)
        world = episode.observation.world
        if args.template is not None:
            goals = ground(domain.template(args.template), world, domain)
        else:
            goals = ground_all(domain, world)
    except (GoalSyntaxError, EpisodeError) as e:
        return _fail(e)
    except KeyError as e:
        return _fail(e.args[0])
    for g in goals:
        unsat = g.unsatisfied_subgoals(world)
        if args.json:
            print(json.dumps({"template": g.template_id, "key": g.key, "qsvo": [list(q) for q in g.qsvos],
                              "bindings": dict(g.bindings), "unsatisfied": len(unsat)}))
        else:
            print(f"{g.template_id:>3}  {len(unsat)}/{len(g.subgoals)} open  {g.text()}")
    if not args.json:
        print(f"{len(goals)} grounded goals on {episode.id}", file=sys.stderr)
    return 0


def _episode_files(paths) -> list[Path]:
    out = []
    for p in map(Path, paths):
        out.extend(sorted(p.glob("*.json")) if p.is_dir() else [p])
    return out


def cmd_check(args) -> int:
    from ..episode import EpisodeError, load_episode
    from ..logic import GoalSyntaxError, ground_all, read_benchmark_goal
    try:
        domain = _domain(args)
    except GoalSyntaxError as e:
        return _fail(e)
    files = _episode_files(args.paths)
    if not files:
        return _fail("no episode files found in " + " ".join(args.paths))
    hits: Counter = Counter()
    totals: Counter = Counter()
    sizes: list[int] = []
    failures = []
    missed = []
    for i, f in enumerate(files, 1):
        try:
            ep = load_episode(f)
            if ep.truth.goal is None:
                raise EpisodeError(f, "_goal", "missing: nothing to check against")
            truth = frozenset(read_benchmark_goal(ep.truth.goal, source=f"{f}: _goal"))
        except (EpisodeError, GoalSyntaxError) as e:
            failures.append({"episode": f.name, "error": str(e)})
            continue
        goals = ground_all(domain, ep.observation.world)  # what the agent sees: never the truth
        sizes.append(len(goals))
        tid = ep.truth.goal_idx
        found = any(g.subgoal_set == truth and (tid is None or g.template_id == tid) for g in goals)
        label = str(tid) if tid is not None else "?"
        totals[label] += 1
        hits[label] += found
        if not found:
            missed.append(f.name)
        if sys.stderr.isatty() and (i % 25 == 0 or i == len(files)):
            print(f"\r{i}/{len(files)}", end="", file=sys.stderr)
    if sys.stderr.isatty():
        print(file=sys.stderr)
    n = sum(totals.values())
    summary = {
        "n": n,
        "overall": (sum(hits.values()) / n) if n else None,
        "by_template": {k: hits[k] / totals[k] for k in sorted(totals, key=lambda s: (not s.isdigit(), int(s) if s.isdigit() else 0))},
        "groundings_per_episode": {"median": statistics.median(sizes) if sizes else None,
                                   "max": max(sizes) if sizes else None},
        "missed": missed,
        "failures": failures,
    }
    print(f"{'template':>8}  {'n':>4}  found")
    for k, share in summary["by_template"].items():
        print(f"{k:>8}  {totals[k]:>4}  {share:.3f}")
    print(f"{'all':>8}  {n:>4}  {summary['overall']:.3f}" if n else "no episodes read")
    print(f"groundings per episode: median {summary['groundings_per_episode']['median']}, "
          f"max {summary['groundings_per_episode']['max']}")
    if failures:
        print(f"{len(failures)} file(s) could not be read:", file=sys.stderr)
        for fl in failures[:10]:
            print(f"  {fl['episode']}: {fl['error'].splitlines()[0]}", file=sys.stderr)
    if args.json_out:
        Path(args.json_out).write_text(json.dumps(summary, indent=2) + "\n")
    return 0 if n and not failures else 1
