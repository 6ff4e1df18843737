"""The domain's lexicon: everyday words for its words (``couch`` = sofa, ``raw`` = uncooked, ``knives`` = knife).

Data, not code: ``lexicon.json`` in the domain folder (domains/handmethat, shipped as symbolic_fiser/_domains),
built from WordNet 3.0 by scripts/build_lexicon.py (its source, relations and hand additions are recorded there
and in the file). The fallback reader (lenient.py) rewrites a sentence's words with it before reading them.

`lexicon()` -> {word or space-joined words: tuple of the domain words it means}; ``()`` means "any object"
(``item``: no category, the reading widens); ``("not", "dusty")`` a negated state.
"""
from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

FILE = "lexicon.json"


@lru_cache(maxsize=4)
def lexicon(folder: str | None = None) -> dict[str, tuple[str, ...]]:
    """The lexicon of a domain folder (default: the HandMeThat domain); {} if the folder has none."""
    if folder is None:
        from ..logic.domain import default_domain_path
        folder = str(default_domain_path())
    path = Path(folder) / FILE
    if not path.is_file():
        return {}
    words = json.loads(path.read_text(encoding="utf-8"))["words"]
    return {w: tuple(v["means"].split()) for w, v in words.items()}


@lru_cache(maxsize=4)
def longest_entry(folder: str | None = None) -> int:
    """How many words the longest entry has (the reader looks n-grams up to that length)."""
    return max((w.count(" ") + 1 for w in lexicon(folder)), default=1)
