"""`symbolic-fiser parse SENTENCE [--episode FILE] [--strict]`: read a request as the default agent reads it.

Prints the kind (bring_me | move_to | change_state), the description, the argument (the destination, None when
unsaid, or the verb), the costs and the concrete readings; with --episode, A(u) in that episode's current world.
"""
from __future__ import annotations

import json
import sys


def register(subparsers) -> None:
    p = subparsers.add_parser("parse", help="read a request (any kind) into its kind, description and argument",
                              description="Read a request as the default agent reads it: the grammar of the "
                              "benchmark's sentences, then the everyday reader (language/lenient_task.py) with the "
                              "domain's lexicon, then 'that'. Without --episode the words are checked against "
                              "the domain's vocabulary; with --episode against that episode's current world, "
                              "and A(u) is listed.")
    p.add_argument("sentence", nargs="?", help="the sentence (default: the episode's own)")
    p.add_argument("--episode", help="an episode file: its current world resolves category words and containers")
    p.add_argument("--strict", action="store_true",
                   help="the grammar only (the old reading path): a sentence it cannot read is an error")
    p.add_argument("--lenient", action="store_true",
                   help="(the default since issue #14; kept for old command lines) if the grammar cannot read "
                   "the sentence, read what the everyday reader can and say what it did not understand, "
                   "corrected, read through the lexicon and dropped")
    p.set_defaults(func=run)


def _dict(u):
    return u.to_dict() if u.level is not None or u.category is None else str(u)


def run(args) -> int:
    from ..episode import EpisodeError, load_episode
    from ..language import SentenceError, literal_objects
    from ..language.listener import UNREAD_NOTE
    from ..language.reading import TaskRead, parse_in_domain, read_task
    from ..language.parser import parse_task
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
    if args.strict and args.lenient:
        print("error: --strict and --lenient exclude each other", file=sys.stderr)
        return 2
    if args.strict:
        try:
            read = TaskRead(parse_task(sentence, world) if world is not None else parse_in_domain(sentence))
        except SentenceError as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
    else:
        read = read_task(sentence, world, lenient=True)
    r = read.reading
    u = r.description
    out = {"sentence": sentence, "kind": r.kind.name, "description": str(u), "argument": r.argument,
           "read_by": read.read_by, "cost": r.cost, "meaning_cost": r.meaning_cost,
           "utterance": str(u), "readings": [_dict(x.description) for x in r.readings()],
           "task_readings": [[x.kind.name, _dict(x.description), x.argument] for x in r.readings()]}
    if read.error is not None:
        out["strict_error"] = read.error
        if read.lenient is not None:  # the description's account (as before issue #24), then the task's
            lt = read.lenient
            out["lenient"] = {**(lt.description.to_info() if lt.description is not None else {}),
                              "task": str(r), "verb": lt.verb, "destination": lt.destination,
                              "task_dropped": list(lt.dropped)}
        else:
            out["unread"] = UNREAD_NOTE
    if world is not None:
        out["objects"] = literal_objects(u, world)
    print(json.dumps(out, indent=2))
    return 0
