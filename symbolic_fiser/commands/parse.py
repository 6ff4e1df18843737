"""`symbolic-fiser parse SENTENCE [--episode FILE]`: read a bring-me sentence, print its structure (and A(u))."""
from __future__ import annotations

import json
import sys


def register(subparsers) -> None:
    p = subparsers.add_parser("parse", help="read a bring-me sentence into its structured utterance",
                              description="Read a sentence of the benchmark's surface language. With --episode, "
                              "check it against that episode's current world and list A(u).")
    p.add_argument("sentence", nargs="?", help="the sentence (default: the episode's own)")
    p.add_argument("--episode", help="an episode file: its current world resolves category words and containers")
    p.add_argument("--strict", action="store_true",
                   help="the grammar only (the old reading path): a sentence it cannot read is an error")
    p.add_argument("--lenient", action="store_true",
                   help="(the default with --episode since issue #14; kept for old command lines) if the grammar "
                   "cannot read the sentence, read what the fallback reader can (language/lenient.py) and say "
                   "what it did not understand, corrected, read through the lexicon and dropped")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..episode import EpisodeError, load_episode
    from ..language import SentenceError, literal_objects, parse_sentence
    world = None
    sentence = args.sentence
    if args.episode:
        try:
            episode = load_episode(args.episode)
        except EpisodeError as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
        world = episode.observation.world
        sentence = sentence if sentence is not None else episode.observation.sentence
    if sentence is None:
        print("error: give a sentence or --episode", file=sys.stderr)
        return 2
    fallback = world is not None and not args.strict
    if args.lenient and world is None:
        print("error: --lenient needs --episode (the reader checks words against the scene)", file=sys.stderr)
        return 2
    extra = {}
    try:
        u = parse_sentence(sentence, world)
    except SentenceError as e:
        if not fallback:
            print(f"error: {e}", file=sys.stderr)
            return 2
        from ..language.lenient import read_leniently
        from ..language.listener import UNREAD_NOTE
        from ..language.utterance import Utterance
        reading = read_leniently(sentence, world)
        if reading is None:  # as the listener does: "that", and said so
            u, extra = Utterance(), {"strict_error": str(e), "unread": UNREAD_NOTE}
        else:
            u, extra = reading.utterance, {"strict_error": str(e), "lenient": reading.to_info()}
    out = {"sentence": sentence, "utterance": str(u), "cost": u.cost,
           "readings": [r.to_dict() if r.level is not None or r.category is None else str(r) for r in u.readings()],
           **extra}
    if world is not None:
        out["objects"] = literal_objects(u, world)
    print(json.dumps(out, indent=2))
    return 0
