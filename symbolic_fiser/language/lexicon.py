"""The domain's lexicon: everyday words for its words (``couch`` = sofa, ``raw`` = uncooked, ``knives`` = knife).

Data, not code: ``lexicon.json`` in the domain folder (domains/handmethat, shipped as symbolic_fiser/_domains),
built from WordNet 3.0 by scripts/build_lexicon.py (its source, relations and hand additions are recorded there
and in the file). The fallback reader (lenient.py) rewrites a sentence's words with it before reading them.

`lexicon()` -> {word or space-joined words: tuple of the domain words it means}; ``()`` means "any object"
(``item``: no category, the reading widens); ``("not", "dusty")`` a negated state.

`task_words()` -> {request verb (one or two words): `TaskWord` (kind name, change_state verb or None)}: the
benchmark's own verbs and everyday ones (``cut up`` = slice, ``switch on`` = toggle, ``place`` = move_to).
`destination_words()` -> {words: True if a destination follows them (``into``), False if they leave it unsaid
(``over there``)}.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

FILE = "lexicon.json"


@dataclass(frozen=True)
class TaskWord:
    """A request verb: the task kind it asks for and, for change_state, the verb."""

    kind: str
    verb: str | None = None


@lru_cache(maxsize=4)
def _raw(folder: str | None) -> dict:
    if folder is None:
        from ..logic.domain import default_domain_path
        folder = str(default_domain_path())
    path = Path(folder) / FILE
    if not path.is_file():
        return {}
    return json.loads(path.read_text(encoding="utf-8"))


@lru_cache(maxsize=4)
def task_words(folder: str | None = None) -> dict[str, TaskWord]:
    """The lexicon's request verbs (``tasks``); {} if the folder has no lexicon or no such section."""
    return {w: TaskWord(v["kind"], v.get("verb")) for w, v in _raw(folder).get("tasks", {}).items()}


@lru_cache(maxsize=4)
def destination_words(folder: str | None = None) -> dict[str, bool]:
    """The words before a move's destination (True) and those that leave it unsaid (False)."""
    return {w: v["means"] == "said" for w, v in _raw(folder).get("destinations", {}).items()}


@lru_cache(maxsize=4)
def lexicon(folder: str | None = None) -> dict[str, tuple[str, ...]]:
    """The lexicon of a domain folder (default: the HandMeThat domain); {} if the folder has none."""
    words = _raw(folder).get("words", {})
    return {w: tuple(v["means"].split()) for w, v in words.items()}


@lru_cache(maxsize=4)
def longest_entry(folder: str | None = None) -> int:
    """How many words the longest entry has (the reader looks n-grams up to that length)."""
    return max((w.count(" ") + 1 for w in lexicon(folder)), default=1)
