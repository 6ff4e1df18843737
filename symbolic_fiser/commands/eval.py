"""`symbolic-fiser eval PATH... --agent NAME`: success by level over episode files or folders (and by task kind and
level when they hold two kinds or more); with `--game`, each episode played as the benchmark's game (`--partial`:
partially observable; `--steps N`: the step limit)."""
from __future__ import annotations

import json
import sys


def register(subparsers) -> None:
    p = subparsers.add_parser("eval", help="evaluate an agent on episode files/folders",
                              description="Run an agent on episodes and report success by level "
                                          "(within the demo length, and within 40 steps), and by task kind and "
                                          "level when the episodes hold several kinds.")
    p.add_argument("paths", nargs="+", metavar="PATH", help="episode JSON files or folders of them")
    p.add_argument("--agent", help="agent name (see `symbolic-fiser agents`); required without --game, whose "
                                    "default is the game's default agent")
    p.add_argument("--game", action="store_true",
                   help="play each episode as the benchmark's game (step by step, the texts only, its reward): "
                        "per level success, score, steps, questions, first_handover")
    p.add_argument("--partial", action="store_true", help="with --game: the partially observable game")
    p.add_argument("--steps", type=int, default=None, metavar="N",
                   help="with --game: the step limit (default 40, the benchmark's)")
    p.add_argument("--jobs", type=int, default=1, help="worker processes (default 1)")
    p.add_argument("--limit", type=int, default=None, help="only the first N episodes")
    p.add_argument("--out", metavar="predictions.jsonl",
                   help="write one JSON line per episode, each as soon as its episode is done")
    p.add_argument("--resume", action="store_true",
                   help="with --out F: skip the episodes already in F and append the rest (an interrupted run "
                        "goes on where it stopped; the summary covers all of them)")
    p.add_argument("--json", metavar="summary.json", help="write the summary as JSON")
    p.add_argument("--paraphrase", type=int, metavar="SEED", default=None,
                   help="the agent hears a paraphrase of each sentence (seeded per file): robustness check")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--progress", dest="progress", action="store_true", default=None,
                   help="always show the progress bar on stderr (default: only on a terminal)")
    g.add_argument("--no-progress", dest="progress", action="store_false")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..agents import registry
    from ..evaluation import format_table, run_eval, summarize
    from ..evaluation.loop import collect_paths
    from ..evaluation.predictions import PredictionsError, run_eval_into

    if args.resume and not args.out:
        print("error: --resume needs --out F (the predictions file to go on with)", file=sys.stderr)
        return 2
    if not args.game and (args.partial or args.steps is not None):
        print("error: --partial and --steps are options of --game", file=sys.stderr)
        return 2
    if args.game and args.paraphrase is not None:
        print("error: --paraphrase is not an option of --game (the game words the sentence itself)", file=sys.stderr)
        return 2
    if args.agent is None:
        if not args.game:
            print("error: --agent NAME is required (see `symbolic-fiser agents`)", file=sys.stderr)
            return 2
        args.agent = registry.DEFAULT_GAME_AGENT
    episode_fn = game = metrics = None
    if args.game:
        from ..evaluation.game import GAME_METRICS, GameEpisode
        if args.steps is not None and args.steps < 1:
            print("error: --steps N needs N >= 1", file=sys.stderr)
            return 2
        episode_fn = GameEpisode(fully=not args.partial, step_limit=args.steps or 40)
        game, metrics = episode_fn.settings, GAME_METRICS
    try:
        registry.entry(args.agent)
        files = collect_paths(args.paths)[:args.limit] if args.limit is not None else collect_paths(args.paths)
        if args.out:
            def started(done: int, dropped: str | None) -> None:
                if dropped:
                    print(f"resume: {dropped}", file=sys.stderr)
                if args.resume:
                    print(f"resume: {done} of {len(files)} episodes already in {args.out}; running "
                          f"{len(files) - done}", file=sys.stderr)

            records, _ = run_eval_into(files, args.agent, args.out, resume=args.resume, jobs=max(1, args.jobs),
                                       progress=args.progress, paraphrase_seed=args.paraphrase, on_start=started,
                                       episode_fn=episode_fn, game=game)
        else:
            records = run_eval(files, args.agent, jobs=max(1, args.jobs), progress=args.progress,
                               paraphrase_seed=args.paraphrase, episode_fn=episode_fn)
    except (KeyError, FileNotFoundError, PredictionsError) as e:
        print(f"error: {e.args[0] if e.args else e}", file=sys.stderr)
        return 2
    summary = summarize(records, args.agent, metrics)
    if game is not None:
        summary["game"] = game
        print(f"game: {'fully' if game['fully'] else 'partially'} observable, step limit {game['steps']}"
              + (" (privileged agent: reads the ground truth)" if registry.entry(args.agent).privileged else ""))
    print(format_table(summary))
    for f in summary["failures"][:10]:
        print(f"failure: {f['episode']}: {f['error']}", file=sys.stderr)
    if len(summary["failures"]) > 10:
        print(f"... and {len(summary['failures']) - 10} more failures (see --json)", file=sys.stderr)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(summary, fh, indent=2)
            fh.write("\n")
    return 0
