"""The everyday reader of requests of every kind: which task a sentence asks for, then what it is about.

Tried only when the grammar (`parser.parse_task`) cannot read a sentence. The request verb is looked for among
the opening words (those before the description's first determiner or demonstrative, as `lenient` finds the
description) in the domain's lexicon (`lexicon.task_words`: ``put`` / ``place`` = move_to, ``cut up`` = slice,
``switch on`` = toggle, ``wash`` = clean, ``get`` = bring_me ...); the first one found decides. A two-word verb
may be split by its object, its second word then ending the request ("turn the lamp on").

- No request verb, or a bring-me one: the sentence is a bring-me request and is read exactly as before issue
  #24 (`lenient.read_leniently` on the whole sentence; None when that reads nothing).
- change_state: the verb is the argument; the words left (verb and split particle taken out) are the
  description, read by `read_leniently`.
- move_to: the destination is the phrase after the last destination word (`lexicon.destination_words`: ``to``,
  ``into``, ``on top of`` ...), read as a container phrase (`lenient.read_destination`); words that leave it
  unsaid (``over there``, ``here``, ``away``) at the end make it None, as the benchmark's "over there"; a
  destination that names no one object of the scene is dropped (None) and said so. The words before it are the
  description.

When unsure, read less: a description that fits no object of the scene is read as "it" (no constraint), with the
kind and argument kept.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..world import World
from .lenient import DEMONSTRATIVES, DETERMINERS, LenientReading, _tokens, read_destination, read_leniently
from .lexicon import TaskWord, destination_words, task_words
from ..kinds import BRING_ME, kind_of
from .task import Reading
from .utterance import Utterance

#: words that may follow the request's last content word ("turn it on, please")
TRAILING = ("please", "pls", "plz", "now", "for", "me", "thanks", "thank", "you", ",")


@dataclass(frozen=True)
class LenientTask:
    """What the everyday reader made of a request: the reading and how it got it."""

    reading: Reading
    verb: str | None = None  # the words read as the request verb (None: none; a bring-me request by default)
    description: LenientReading | None = None  # the fallback reader's reading of the description
    destination: str | None = None  # the words read as the destination phrase
    dropped: tuple[str, ...] = ()  # what it read but did not use (why, in words)

    def to_info(self) -> dict:
        out = {"reading": str(self.reading), "verb": self.verb, "destination": self.destination,
               "dropped": list(self.dropped)}
        if self.description is not None:
            out["description"] = self.description.to_info()
        return out


def _last_content(tokens: list[str], start: int) -> int | None:
    """The index of the last token from `start` that is not a trailing filler ("please", ",")."""
    i = len(tokens) - 1
    while i >= start and tokens[i] in TRAILING:
        i -= 1
    return i if i >= start else None


def find_verb(tokens: list[str], words: dict[str, TaskWord] | None = None):
    """The request verb of a tokenised sentence: (TaskWord, index, number of tokens, index of a split second
    word or None) or None. Looked for among the opening words only."""
    words = task_words() if words is None else words
    end = next((i for i, t in enumerate(tokens) if t in DETERMINERS + DEMONSTRATIVES), len(tokens))
    split: dict[str, list[tuple[str, str]]] = {}
    for phrase in words:
        first, _, second = phrase.partition(" ")
        if second and " " not in second:
            split.setdefault(first, []).append((second, phrase))
    for i in range(end):
        for n in (2, 1):
            if i + n <= end and " ".join(tokens[i:i + n]) in words:
                return words[" ".join(tokens[i:i + n])], i, n, None
        last = _last_content(tokens, i + 2)
        for second, phrase in split.get(tokens[i], ()):
            if last is not None and tokens[last] == second:
                return words[phrase], i, 1, last
    return None


def _destination_split(rest: list[str], said_words: dict[str, bool]):
    """Where a move's destination phrase starts in `rest`: (start of the destination words, number of them,
    said) or None. Unsaid words count only at the end; otherwise the last destination word is taken."""
    longest = max((w.count(" ") + 1 for w in said_words), default=1)
    last = _last_content(rest, 0)
    if last is None:
        return None
    for n in range(longest, 0, -1):  # "over there" / "here" at the end
        k = last - n + 1
        if k >= 0 and said_words.get(" ".join(rest[k:last + 1])) is False:
            return k, n, False
    for k in range(last, -1, -1):
        for n in range(longest, 0, -1):
            if said_words.get(" ".join(rest[k:k + n])):
                while k > 0 and any(said_words.get(" ".join(rest[k - 1:k - 1 + m]))
                                    for m in range(2, longest + 1)):
                    k -= 1  # "back in", "in to": the longer phrase that ends here
                    n = next(m for m in range(longest, 1, -1) if said_words.get(" ".join(rest[k:k + m])))
                return k, n, True
    return None


def read_task_leniently(text: str, world: World | None) -> LenientTask | None:
    """The everyday reading of a request against `world` (None: the domain's words alone). None only for a
    bring-me request `read_leniently` cannot read (as before: the listener then reads "that")."""
    if not isinstance(text, str):
        raise TypeError(f"a sentence is a string, got {type(text).__name__}")
    tokens = _tokens(text)
    found = find_verb(tokens)
    if found is None or kind_of(found[0].kind).argument == "none":
        got = read_leniently(text, world)
        if got is None:
            return None
        verb = None if found is None else " ".join(tokens[found[1]:found[1] + found[2]])
        return LenientTask(Reading(BRING_ME, got.utterance), verb, got)
    word, i, n, split_at = found
    kind = kind_of(word.kind)
    verb = " ".join(tokens[i:i + n]) + ("" if split_at is None else " ... " + tokens[split_at])
    rest = [t for k, t in enumerate(tokens[i + n:], start=i + n) if k != split_at]
    dropped: list[str] = []
    argument = word.verb if kind.argument == "verb" else None
    destination = None
    if kind.argument == "destination":
        cut = _destination_split(rest, destination_words())
        if cut is not None:
            k, m, said = cut
            destination = " ".join(rest[k:])
            if said:
                argument, _, why = read_destination(" ".join(rest[k + m:]), world)
                if argument is None:
                    dropped.append("destination: " + ("; ".join(why) or f"nothing read in {destination!r}"))
            rest = rest[:k]
    got = read_leniently(" ".join(rest), world)
    if got is None:
        dropped.append("description: no object of the scene fits what was read; read as 'it'")
    description = got.utterance if got is not None else Utterance()
    return LenientTask(Reading(kind, description, argument), verb, got, destination, tuple(dropped))
