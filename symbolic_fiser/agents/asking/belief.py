"""The asking robot's belief: a distribution over what the human meant, and how answers and hand-overs change it.

A belief is a table of meanings (each an {attr: value} description, as the benchmark's ``_meaning[1]``, with its
extension A(m) over the scene's objects) and a weight per meaning. Its source is the `fiser` listener's posterior
L(m | sentence, actions) over its meaning space (`ListenerResult.meaning_weights`).

The observation model is exact and deterministic: the human answers question q with ``answers.answer(q, m,
world)``, so hearing answer a keeps the meanings m whose answer is a and renormalises. A wrong hand-over of o
says o ∉ A(m): the meanings whose extension holds o are dropped. Answers are compared after the game's text
cleaning (`#` → space, commas removed, spaces collapsed); the answer to "can you say it clearly" lists the
meaning's states in the order of the human's own dict, which the robot does not know, so that answer is compared
as a multiset of words.

When no meaning of the table agrees with what was heard (the listener gave the true meaning no mass), the belief
falls back to every meaning of the scene that the sentence literally fits and that agrees with everything heard,
equally weighted (`fallback_table`).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Mapping, Sequence

import numpy as np

from ...game import texts
from ...game.answers import CLEARLY, QUESTIONS, answer
from ...language.meanings import MeaningSpace
from ...world import World

#: questions the robot weighs: every question with an answer for a bring-me task
ASKABLE: tuple[str, ...] = tuple(q for q in QUESTIONS if "place it" not in q)


def clean(text: str) -> str:
    """The game's cleaning of an answer it sends: `#` → space, commas removed, whitespace collapsed."""
    return texts.collapse(texts.clean(text))


def answer_key(question: str, text: str) -> str:
    """The form in which an answer is compared: cleaned; for "can you say it clearly", its sorted words."""
    t = clean(text)
    return " ".join(sorted(t.split())) if question == CLEARLY else t


@dataclass
class MeaningTable:
    """Meanings (rows) × objects (columns), with each meaning's answer to every askable question, coded."""

    names: tuple[str, ...]
    extension: np.ndarray  # M × N bool
    meanings: list[dict]
    world: World
    questions: tuple[str, ...] = ASKABLE
    codes: dict[str, np.ndarray] = field(default_factory=dict)  # question -> (M,) answer code
    texts: dict[str, list[str]] = field(default_factory=dict)  # question -> answer key of each code

    def __post_init__(self):
        for q in self.questions:
            keys = [answer_key(q, answer(q, m, self.world)) for m in self.meanings]
            uniq = list(dict.fromkeys(keys))
            index = {k: i for i, k in enumerate(uniq)}
            self.codes[q] = np.fromiter((index[k] for k in keys), dtype=np.int64, count=len(keys))
            self.texts[q] = uniq

    def __len__(self) -> int:
        return len(self.meanings)

    @cached_property
    def stacked_codes(self) -> tuple[np.ndarray, np.ndarray]:
        """(offsets, codes): every question's answer codes, questions × meanings, question k's shifted by
        offsets[k] (so one bincount counts the answers of all questions)."""
        sizes = [len(self.texts[q]) for q in self.questions]
        offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
        coded = np.stack([self.codes[q] + offsets[k] for k, q in enumerate(self.questions)]) \
            if self.questions else np.zeros((0, len(self)), dtype=np.int64)
        return offsets, coded

    def mask_for(self, question: str, heard: str) -> np.ndarray:
        """The meanings whose answer to `question` is `heard` (an answer as the game sends it)."""
        key = answer_key(question, heard)
        codes = self.codes.get(question)
        if codes is None:
            return np.array([answer_key(question, answer(question, m, self.world)) == key
                             for m in self.meanings], dtype=bool)
        try:
            return codes == self.texts[question].index(key)
        except ValueError:
            return np.zeros(len(self.meanings), dtype=bool)

    def holding(self, obj: str) -> np.ndarray:
        """The meanings whose extension holds `obj`."""
        try:
            j = self.names.index(obj)
        except ValueError:
            return np.zeros(len(self.meanings), dtype=bool)
        return self.extension[:, j].copy()


@dataclass
class Belief:
    """Weights over a `MeaningTable`'s meanings (normalised; all zero when nothing fits), and what was heard."""

    table: MeaningTable
    weights: np.ndarray
    heard: tuple = ()  # (question, answer) pairs so far
    wrong: tuple[str, ...] = ()  # objects handed over that were not meant
    fallback: bool = False  # the table is the fallback table (the listener's meanings all ruled out)

    @property
    def empty(self) -> bool:
        return not self.weights.sum() > 0

    def _with(self, keep: np.ndarray, **changes) -> "Belief":
        w = np.where(keep, self.weights, 0.0)
        total = w.sum()
        return Belief(self.table, w / total if total > 0 else w, **changes, fallback=self.fallback)

    def hear(self, question: str, text: str) -> "Belief":
        """The belief after the human answered `question` with `text`."""
        return self._with(self.table.mask_for(question, text), heard=self.heard + ((question, text),),
                          wrong=self.wrong)

    def handed_wrong(self, obj: str) -> "Belief":
        """The belief after `obj` was handed over and the goal was not reached: obj ∉ A(m)."""
        return self._with(~self.table.holding(obj), heard=self.heard, wrong=self.wrong + (obj,))

    def object_probs(self) -> np.ndarray:
        """P(o ∈ A(m)) per object (column)."""
        return self.weights @ self.table.extension

    def top_meanings(self, k: int = 5) -> list[tuple[dict, float]]:
        from ...ranking import order
        idx = np.flatnonzero(self.weights > 0)
        return [(self.table.meanings[i], float(self.weights[i]))
                for i in idx[order(self.weights[idx], idx)][:k]]


def listener_belief(result, world: World, min_share: float = 0.0) -> Belief | None:
    """The belief from a `ListenerResult`: its meanings with posterior mass (at least `min_share` of the heaviest),
    or None when the listener has no meaning posterior (its literal fallback or no referent)."""
    pr = result.meaning_weights
    space: MeaningSpace | None = getattr(result, "space", None)
    if pr is None or space is None or not np.sum(pr) > 0:
        return None
    pr = np.asarray(pr, dtype=np.float64)
    rows = np.flatnonzero(pr > max(min_share * pr.max(), 0.0))
    ext = np.asarray(result.extension[rows], dtype=bool)
    cols = np.flatnonzero(ext.any(axis=0))
    table = MeaningTable(tuple(result.names[j] for j in cols), ext[:, cols],
                         [space.attributes(int(i)) for i in rows], world)
    w = pr[rows]
    return Belief(table, w / w.sum())


def fallback_table(world: World, readings: Sequence[Mapping[str, object]]) -> MeaningTable:
    """Every meaning of the scene (no location in its extension) that one of the sentence's `readings` (each a
    {attr: value} dict; {} for "that") literally fits: every object the meaning holds is one the reading is true
    of (A(m) ⊆ A(u), so a type fits the class word above it)."""
    from ...language.semantics import literal_objects
    from ...language.utterance import Utterance
    space = MeaningSpace(world)
    fits = np.zeros(len(space.names), dtype=bool)
    index = {n: j for j, n in enumerate(space.names)}
    for r in readings:
        try:
            fits[[index[n] for n in literal_objects(Utterance.from_dict(dict(r)), world) if n in index]] = True
        except (ValueError, KeyError):
            continue
    ext = space.extension
    ok = ext.any(axis=1) & ~(ext & ~fits[None, :]).any(axis=1) & ~space.touches_location
    rows = np.flatnonzero(ok)
    ext = ext[rows]
    cols = np.flatnonzero(ext.any(axis=0))
    return MeaningTable(tuple(space.names[j] for j in cols), ext[:, cols],
                        [space.attributes(int(i)) for i in rows], world)


def sentence_readings(sentence: str, world: World) -> list[dict]:
    """The concrete descriptions (the benchmark's dicts) a sentence may stand for on `world`: the readings of
    what the listener reads ("clean" both ways, every level of the category word); [{}] ("that") when none."""
    from ...language.listener import read_sentence
    utterance, _, _ = read_sentence(sentence, world)
    out = []
    for r in utterance.readings() if not utterance.is_that else [utterance]:
        try:
            out.append(r.to_dict())
        except ValueError:
            continue
    return out or [{}]


def fallback_belief(world: World, readings, heard=(), wrong=()) -> Belief:
    """The fallback belief: `fallback_table`'s meanings that agree with every answer `heard` and hold no object
    of `wrong`, equally weighted."""
    table = fallback_table(world, readings)
    b = Belief(table, np.full(len(table), 1.0 / max(len(table), 1)) if len(table) else np.zeros(0),
               fallback=True)
    for q, a in heard:
        b = b.hear(q, a)
    for o in wrong:
        b = b.handed_wrong(o)
    return b
