"""Word-level tokenizer with hashed character n-grams (fastText style), robust to typos and unknown words.

A word's embedding is the sum of two parts: its own row in a small fixed vocabulary (or the ``[UNK]`` row), and
the mean of the rows of its character n-grams, hashed into `n_buckets` buckets (``<`` and ``>`` mark the word's
ends: ``dusty`` → ``<d du us st ty y> <du dus ust sty ty>``). A typo (``dsuty``) or a paraphrase's new word
(``dirty``) misses the vocabulary but shares most of its n-grams with the original, so it lands near it.

The vocabulary is built from the domain itself, not from a word list: the base words of the benchmark's surface
language (`BASE_WORDS`: function words, state, colour, size and class words, digits) plus every word of the
training candidates' descriptions (types, subclasses, location names, as the worlds contain them). It is saved
inside the weights file, so a model always comes with the vocabulary it was trained with. Hashing uses CRC-32,
which is stable across processes (Python's ``hash`` of a string is not).
"""
from __future__ import annotations

import zlib
from typing import Iterable, Sequence

from .data import CLASS_WORDS, COLOUR_WORDS, FUNCTION_WORDS, SIZE_WORDS, STATE_WORDS

PAD, UNK, CLS, SEP = "[PAD]", "[UNK]", "[CLS]", "[SEP]"
SPECIALS = (PAD, UNK, CLS, SEP)


def _base_words() -> tuple[str, ...]:
    ws: set[str] = set(FUNCTION_WORDS) | set(CLASS_WORDS) | set(COLOUR_WORDS) | set(SIZE_WORDS)
    for yes, no in STATE_WORDS.values():
        ws.update(yes.split())
        ws.update(no.split())
    ws.update(str(d) for d in range(10))
    ws.update(("not", "inside", "ontop"))
    return tuple(sorted(ws))


#: The words every vocabulary holds (after the four special tokens).
BASE_WORDS = _base_words()


def domain_words(domain=None) -> list[str]:
    """Every class, subclass, type and location name of a goal domain (default: the HandMeThat domain of
    ``symbolic_fiser.logic.load_domain()``), lower-cased, for the vocabulary."""
    if domain is None:
        from ...logic import load_domain
        domain = load_domain()
    ws = [c.lower() for c in domain.classes] + list(domain.subclass_types) + list(domain.type_subclass)
    ws += list(domain.locations)
    return sorted(set(w.lower() for w in ws))


class Tokenizer:
    """Maps words to (vocabulary id, hashed n-gram buckets). Immutable apart from a per-instance memo."""

    def __init__(self, vocab: Sequence[str], n_buckets: int = 4096, ngram_sizes: Sequence[int] = (2, 3),
                 max_ngrams: int = 32):
        vocab = list(vocab)
        if tuple(vocab[:4]) != SPECIALS:
            raise ValueError(f"a vocabulary starts with {SPECIALS}, got {vocab[:4]}")
        if len(set(vocab)) != len(vocab):
            raise ValueError("the vocabulary has duplicate words")
        self.vocab = tuple(vocab)
        self.index = {w: i for i, w in enumerate(vocab)}
        self.n_buckets = int(n_buckets)
        self.ngram_sizes = tuple(int(n) for n in ngram_sizes)
        self.max_ngrams = int(max_ngrams)
        self._memo: dict[str, tuple[int, tuple[int, ...]]] = {}
        self._similar: dict[tuple[str, str], bool] = {}

    @classmethod
    def build(cls, words: Iterable[str], **kw) -> "Tokenizer":
        """A vocabulary of the specials, `BASE_WORDS` and the given domain words (sorted, deduplicated)."""
        extra = sorted({w for w in words if w and w not in SPECIALS} - set(BASE_WORDS))
        return cls(list(SPECIALS) + list(BASE_WORDS) + extra, **kw)

    def __len__(self) -> int:
        return len(self.vocab)

    def ngrams(self, word: str) -> list[str]:
        """The word's character n-grams (deduplicated, in order, at most `max_ngrams`); none for specials."""
        if word in SPECIALS:
            return []
        s = f"<{word}>"
        out: list[str] = []
        seen: set[str] = set()
        for n in self.ngram_sizes:
            for i in range(len(s) - n + 1):
                g = s[i:i + n]
                if g not in seen:
                    seen.add(g)
                    out.append(g)
        return out[:self.max_ngrams]

    def bucket(self, gram: str) -> int:
        return zlib.crc32(gram.encode("utf-8")) % self.n_buckets

    def lookup(self, word: str) -> tuple[int, tuple[int, ...]]:
        """(vocabulary id or UNK's, n-gram bucket ids) of one word."""
        hit = self._memo.get(word)
        if hit is None:
            hit = (self.index.get(word, 1), tuple(dict.fromkeys(self.bucket(g) for g in self.ngrams(word))))
            self._memo[word] = hit
        return hit

    def similar(self, a: str, b: str) -> bool:
        """Near-identical spellings (a typo apart): one edit (insert, delete, substitute, swap two neighbours)
        when the longer word has at least 4 letters, or half of their n-grams shared (Jaccard ≥ 0.5)."""
        if a == b:
            return True
        if a in SPECIALS or b in SPECIALS:
            return False
        key = (a, b) if a < b else (b, a)
        hit = self._similar.get(key)
        if hit is None:
            hit = (max(len(a), len(b)) >= 4 and edit_distance_at_most_one(a, b)) or _jaccard(
                self.lookup(a)[1], self.lookup(b)[1]) >= 0.5
            self._similar[key] = hit
        return hit


def _jaccard(x: tuple[int, ...], y: tuple[int, ...]) -> float:
    sx, sy = set(x), set(y)
    return len(sx & sy) / len(sx | sy) if sx or sy else 0.0


def edit_distance_at_most_one(a: str, b: str) -> bool:
    """Optimal-string-alignment distance ≤ 1: equal, or one insertion, deletion, substitution or swap of
    neighbours."""
    if a == b:
        return True
    la, lb = len(a), len(b)
    if abs(la - lb) > 1:
        return False
    i = 0
    while i < min(la, lb) and a[i] == b[i]:
        i += 1
    if la == lb:
        if a[i + 1:] == b[i + 1:]:
            return True  # substitution
        return i + 1 < la and a[i] == b[i + 1] and a[i + 1] == b[i] and a[i + 2:] == b[i + 2:]  # swap
    if la > lb:
        return a[i + 1:] == b[i:]  # deletion from a
    return a[i:] == b[i + 1:]  # insertion into a
