"""`symbolic-fiser train-reranker --data DIR --out FILE [--epochs N] [--seed S] ...`: train the language reranker
on the project's own generated episodes (needs torch: pip install torch==2.13.0)."""
from __future__ import annotations

import importlib
import shlex
import sys
import time
from pathlib import Path

SHARED = Path(__file__).resolve().parents[2].parent / "shared"
DEFAULT_CANDIDATES = "symbolic_fiser.language.reranker.fiser_candidates:FiserCandidates"
PLACEHOLDER_CANDIDATES = "symbolic_fiser.language.reranker.episodes:literal_candidates"


def register(subparsers) -> None:
    p = subparsers.add_parser("train-reranker", help="train the learned language reranker (needs torch==2.13.0)",
                              description=__doc__)
    p.add_argument("--data", nargs="+", required=True, metavar="DIR",
                   help="folders (or files) of generated episode JSON files; never the shared test data")
    p.add_argument("--out", required=True, metavar="FILE", help="weights file to write (.npz); the model card "
                   "goes next to it as <stem>.card.json")
    p.add_argument("--epochs", type=int, default=10)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--paraphrases", type=int, default=1, metavar="K",
                   help="paraphrased copies of each episode's sentence added to the training set (default 1)")
    p.add_argument("--candidates", default=DEFAULT_CANDIDATES, metavar="MODULE:FUNC",
                   help="candidate function observation -> list[Candidate], or a class whose instances are one "
                        "(default: the fiser stages, FiserCandidates; the placeholder without plan recognition and "
                        f"listener: {PLACEHOLDER_CANDIDATES})")
    p.add_argument("--limit", type=int, default=None, help="use only the first N episode files")
    p.add_argument("--batch-size", type=int, default=32)
    p.add_argument("--lr", type=float, default=2e-3)
    p.add_argument("--threads", type=int, default=1, help="torch threads (fixed, for determinism; default 1)")
    p.add_argument("--jobs", type=int, default=1,
                   help="worker processes for turning episodes into examples (same examples with any value)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.set_defaults(func=run)


def load_candidate_fn(spec: str):
    module, _, attr = spec.partition(":")
    if not module or not attr:
        raise ValueError(f"--candidates {spec!r}: expected MODULE:FUNC")
    try:
        fn = getattr(importlib.import_module(module), attr)
    except (ImportError, AttributeError) as e:
        raise ValueError(f"--candidates {spec!r}: {e}") from None
    if isinstance(fn, type):
        fn = fn()
    if not callable(fn):
        raise ValueError(f"--candidates {spec!r} is not callable")
    return fn


def _inside_shared(path: Path) -> bool:
    try:
        path.resolve().relative_to(SHARED.resolve())
        return True
    except ValueError:
        return False


def run(args) -> int:
    from ..language.reranker.episodes import episode_files, examples_from_episodes, recall_at
    from ..language.reranker.tokenizer import domain_words
    from ..language.reranker.train import TORCH_HINT, train

    try:
        for d in args.data:
            if _inside_shared(Path(d)):
                raise ValueError(f"{d}: that is the shared test data; train on the project's own generated "
                                 "episodes (symbolic-fiser generate ...)")
        fn = load_candidate_fn(args.candidates)
        files = episode_files(args.data)
        if args.limit is not None:
            files = files[:args.limit]
        if not files:
            raise ValueError(f"no episode files (*.json) in {' '.join(args.data)}")
        try:
            import torch  # noqa: F401
        except ImportError:
            raise ValueError(TORCH_HINT) from None
    except (ValueError, FileNotFoundError) as e:
        print(f"train-reranker: {e}", file=sys.stderr)
        return 2
    t0 = time.time()
    stats: dict = {}
    from ..language.reranker.train import Progress
    bar = None if args.no_progress else Progress(len(files))
    examples = examples_from_episodes(files, fn, paraphrases=args.paraphrases, seed=args.seed,
                                      keep_unlabelled=True, stats=stats, jobs=args.jobs,
                                      on_episode=(lambda: bar.update(1, "train-reranker: episodes -> examples"))
                                      if bar else None)
    if bar:
        bar.close()
    recall = recall_at(examples)
    print(f"{stats['episodes']} episodes -> {stats['examples']} examples ({args.paraphrases} paraphrases each); "
          f"candidates contain a member of A(m) in {recall:.1%}; {time.time() - t0:.1f} s", file=sys.stderr)
    command = "symbolic-fiser train-reranker " + " ".join(shlex.quote(a) for a in sys.argv[2:]) \
        if len(sys.argv) > 2 and sys.argv[1] == "train-reranker" else \
        f"symbolic-fiser train-reranker --data {' '.join(args.data)} --out {args.out} --epochs {args.epochs} " \
        f"--seed {args.seed} --paraphrases {args.paraphrases} --candidates {args.candidates}"
    card = {"data": {"folders": [str(d) for d in args.data], "episodes": stats["episodes"],
                     "examples": stats["examples"], "unlabelled": stats["unlabelled"],
                     "candidate_recall": recall, "paraphrases_per_episode": args.paraphrases,
                     "candidate_fn": args.candidates,
                     "note": "project-generated episodes only; labels from _objects_in_meaning"},
            "command": command}
    try:
        result = train(examples, epochs=args.epochs, seed=args.seed, out=args.out, batch_size=args.batch_size,
                       lr=args.lr, threads=args.threads, progress=not args.no_progress, card=card,
                       vocab_words=domain_words())
    except ValueError as e:
        print(f"train-reranker: {e}", file=sys.stderr)
        return 2
    m = result.metrics
    line = f"wrote {args.out}: {result.card['parameters']} parameters; train top-1 {m['train_top1']:.3f}"
    if "val_top1" in m:
        line += (f", held-out top-1 {m['val_top1']:.3f} (first candidate {m['val_top1_first_candidate']:.3f}, "
                 f"listener_prob {m['val_top1_listener_prob']:.3f})")
    print(line + f"; {result.card['train_seconds']} s")
    return 0
