"""A fallback reader for sentences the strict grammar cannot read: it reads what it can, and no more.

`parse_sentence` reads the benchmark's templated sentences exactly. People say the same thing in other ways
("Could you pass me the small blue box that is closed?", "the one inside the refridgerator"). `read_leniently`
is tried only when the strict parse has failed (see `listener.listen_observation`), so a templated sentence
always reads exactly as before. It is generic, not a table of paraphrases:

1. **Where the description is.** The opening words carry no information (spec §5 step 7): everything before the
   first determiner (``the a an some any`` or a demonstrative ``that this it those ...``) is skipped. A
   description that starts with a demonstrative is read as "that" (no constraint), as the benchmark's "that" is.
2. **Words, by what the domain calls things** (`logic.load_domain()`: classes, subclasses, types, locations,
   state words; the scene's own types; the grammar's words). Space-joined multiword names are joined
   (``tea bag`` → ``tea_bag``, ``counter top`` → ``countertop``); plural and ``-ed`` forms are reduced when the
   stem is a domain word (``cups``, ``opened``); an unknown word of five letters or more is matched to the one
   word within edit distance 1 (2 from nine letters; optimal string alignment, from rapidfuzz: a transposition
   counts 1) among the words of its role (an object word; a container word after a preposition) and the
   function words, only when that match is unique.
   Shorter words are never corrected (``big`` is one letter from ``bag``, ``raw`` from ``rag``).
3. **Structure.** State, colour and size words anywhere in the description (any order, ``and``, ``that is X``
   relative clauses, ``not X``); one category word (two different ones: none is read); a position: ``in inside
   within into from on onto atop on top of`` + a container (location or receptacle type) with its size, colour
   and id (``(box 1)``, ``box 1``, ``box #1``, ``number 1``). The relation is the one the container holds
   things by (``from the cabinet`` = inside it). Size/colour words right after a receptacle container that fit
   it describe the container. An id label without a preposition ("the large red box (box 0)") could name the
   object itself or its container: it is read as neither. Negation: ``not``/``isn't`` X inverts a true/false
   state; a negated colour, size, category or position, and anything after ``other``/``but``/``except``
   ..., is not read.
4. **When unsure, read less.** An unknown word is skipped (``dirty``, ``fridge``), a position whose container is
   unknown, missing from the scene or ambiguous is dropped, a category word naming nothing in the scene is
   dropped, and a reading that fits no object in the scene is no reading (None): constraints are never invented.

5. **Everyday words and forms** (issue #14). Before reading, words are rewritten with the domain's lexicon
   (`lexicon.py`: data built from WordNet, ``couch`` → sofa, ``raw`` → uncooked, ``item`` → any object);
   ``hasn't been`` / ``wasn't`` / ``neither ... nor`` negate, ``not X or Y`` negates both, ``un`` + a state word
   is its negation; a position fronted before the description is read; what follows a demonstrative still
   describes the object (``that one on the sofa``), ``that thing`` being the everyday thing (no class).

`read_leniently(text, world) -> LenientReading | None` with the `Utterance`, the words skipped, the corrections
made, the words read through the lexicon and the constraints dropped (for the listener's info and the failure
breakdown). With ``world=None`` (no scene: the `parse` command without an episode) the words are the domain's
alone and nothing is checked against a scene: a category word is kept, a container is named by its type (and id
if said; `parser.resolve` resolves it against a world later), its relation is the domain's for a location and
the preposition's for a receptacle (``from`` a receptacle: dropped, which way it holds things is the scene's).
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

from rapidfuzz import process
from rapidfuzz.distance import OSA

from ..world import CLASSES, World
from .lexicon import lexicon, longest_entry
from .parser import STATE_WORDS as PARSER_STATE_WORDS
from .semantics import literal_objects
from .utterance import CLEAN, COLORS, SIZES, Utterance

#: whether `listen_observation` (so the fiser agents) uses the fallback when the strict parse fails. On since
#: issue #14 (natural wording: the grammar first, this reader when it fails, "that" when neither reads);
#: `fiser-strict` is the old path (grammar only). See docs/language.md, "Natural wording".
LENIENT_DEFAULT = True

#: the benchmark's one-word state words (the parser's table); "not soaked" is read as "not" + "soaked"
STATE_WORDS: dict[str, tuple[str, bool]] = {w: v for w, v in PARSER_STATE_WORDS.items() if " " not in w}
DETERMINERS = ("the", "a", "an", "some", "any")
DEMONSTRATIVES = ("that", "this", "it", "those", "these", "them")
#: "not X" / "isn't X" inverts a true-or-false state; other negating words only drop what they apply to
INVERTING = ("not", "isn", "aren", "never", "non", "hasn", "hadn", "haven", "wasn", "weren", "doesn", "didn",
             "isnt", "arent", "hasnt", "havent", "wasnt", "doesnt", "didnt", "ain", "neither", "nor")
NEGATING = INVERTING + ("no", "without", "except", "besides", "other", "than", "nor", "neither", "don", "but")
PREPOSITIONS = ("in", "inside", "within", "into", "from", "on", "onto", "atop", "at", "off", "out")
#: function words of requests: never corrected, never reported as skipped
FUNCTION_WORDS = frozenset("""
the a an some any that this it those these them one ones thing is are was be and or but with of to for at by
in inside within into from on onto atop top off out over under there here which who what where please pls
plz thanks thank you can could would will shall should may might must do does did i me my we us our your
give hand bring pass get grab fetch take toss want need like have has had let lets kindly just also now
hey hi okay ok so too very really sitting lying standing placed kept put left s d ll re ve t m
been yet still already got gotten being something anything over here mind possibly maybe um uh well oh yeah
actually think sure help sorry excuse right resting located see seen look looks pick up throw reach quick
quickly when whenever love hmm bit
""".split()) | frozenset(NEGATING)


@dataclass(frozen=True)
class LenientReading:
    """What the lenient reader made of a sentence: the description, and what it did not use."""

    utterance: Utterance
    skipped: tuple[str, ...] = ()  # words of the description it could not read
    corrected: tuple[tuple[str, str], ...] = ()  # (word as written, domain word it was read as)
    dropped: tuple[str, ...] = ()  # constraints it read but dropped (why, in words)
    translated: tuple[tuple[str, str], ...] = ()  # (words as written, domain words the lexicon reads them as)

    def to_info(self) -> dict:
        return {"reading": str(self.utterance), "skipped": list(self.skipped),
                "corrected": [list(c) for c in self.corrected], "dropped": list(self.dropped),
                "lexicon": [list(c) for c in self.translated]}


@dataclass(frozen=True)
class _Vocab:
    categories: dict[str, tuple[str, str]]  # word -> (level, canonical name), coarsest level first
    containers: frozenset[str]  # location and receptacle types
    words: frozenset[str]  # every domain word (for typo matching), incl. state, colour, size words


@lru_cache(maxsize=1)
def _vocab() -> _Vocab:
    from ..logic import load_domain
    d = load_domain()
    cats: dict[str, tuple[str, str]] = {}
    for c in CLASSES:
        if c != "LOCATION":
            cats[c.lower()] = ("class", c)
    for s, c in d.subclass_class.items():
        if c != "LOCATION":
            cats.setdefault(s, ("subclass", s))
    receptacle_types = set()
    for t, s in d.type_subclass.items():
        c = d.subclass_class.get(s)
        if c == "LOCATION":
            continue
        cats.setdefault(t, ("type", t))
        if c == "RECEPTACLE":
            receptacle_types.add(t)
    containers = frozenset(set(d.locations) | receptacle_types)
    words = frozenset(set(cats) | containers | set(STATE_WORDS) | set(COLORS) | set(SIZES) | {"not"})
    return _Vocab(cats, containers, words)


def _scene_vocab(world: World | None) -> _Vocab:
    """The domain's words plus the scene's own (a scene may hold a type the domain file does not list)."""
    base = _vocab()
    if world is None:
        return base
    cats = dict(base.categories)
    containers = set(base.containers)
    for o in world:
        if o.is_location:
            containers.add(o.type)
            continue
        cats.setdefault(o.subclass, ("subclass", o.subclass))
        cats.setdefault(o.type, ("type", o.type))
        if o.is_receptacle:
            containers.add(o.type)
    if len(cats) == len(base.categories) and len(containers) == len(base.containers):
        return base
    return _Vocab(cats, frozenset(containers), base.words | set(cats) | containers)


# -- words ------------------------------------------------------------------------------------------------------
_TOKEN = re.compile(r"[a-z0-9_]+(?:-[a-z0-9_]+)*|[()#,]")  # "that's" -> that, s


def _tokens(text: str) -> list[str]:
    return _TOKEN.findall(text.lower())


def _max_edits(word: str) -> int:
    return 0 if len(word) < 5 else 1 if len(word) < 9 else 2


def _stem(word: str, known) -> str | None:
    """A plural or -ed form of a known word (``cups`` → cup, ``berries`` → berry, ``opened`` → open)."""
    cands = []
    if word.endswith("ies"):
        cands.append(word[:-3] + "y")
    if word.endswith("es"):
        cands.append(word[:-2])
    if word.endswith("s"):
        cands.append(word[:-1])
    if word.endswith("ed"):
        cands.append(word[:-2])
    for c in cands:
        if c in known:
            return c
    return None


@lru_cache(maxsize=16)
def _typo_candidates(targets: frozenset[str]) -> tuple[str, ...]:
    """The words a typo may be corrected to (multiword names are matched only after joining), sorted."""
    return tuple(sorted(c for c in targets | FUNCTION_WORDS if "_" not in c))


@lru_cache(maxsize=4096)  # the same unknown word against the same role's words: one search
def _correct(word: str, targets: frozenset[str]) -> str | None:
    """The unique word of `targets` or a function word within the allowed edit distance of `word`, else None
    (a function word as the answer means: it is that function word misspelt, not a domain word). The distance is
    the optimal-string-alignment distance (a transposition counts 1), from rapidfuzz."""
    k = _max_edits(word)
    if k == 0 or any(ch.isdigit() for ch in word):
        return None
    hits = process.extract(word, _typo_candidates(targets), scorer=OSA.distance, score_cutoff=k, limit=None)
    if not hits:
        return None
    best = min(h[1] for h in hits)
    found = [h[0] for h in hits if h[1] == best]
    return found[0] if len(found) == 1 else None


@dataclass
class _Word:
    text: str  # as read (joined, stemmed)
    written: str
    known: bool  # a domain word, function word, number or bracket
    lexicon: bool = False  # read through the domain's lexicon (``couch`` → sofa)


def _from_lexicon(tokens: list[str], i: int, vocab: _Vocab, lex: dict, longest: int, single: bool):
    """The lexicon's words for the longest entry starting at tokens[i] (of 2+ words, or of 1 with `single`):
    (list of _Word, number of tokens used) or None."""
    for n in range(min(longest, len(tokens) - i), 0 if single else 1, -1):
        key = " ".join(tokens[i:i + n])
        means = lex.get(key)
        if means is None:
            continue
        written = " ".join(tokens[i:i + n])
        out = [_Word(m, written, True, True) for m in means] or [_Word("one", written, True, True)]
        return out, n
    return None


def _un_state(token: str) -> list[_Word] | None:
    """``unopened``-style words: "un" + a true/false state word (as written, or through the lexicon) = not it."""
    if not token.startswith("un") or len(token) < 5:
        return None
    rest = token[2:]
    means = (rest,) if rest in STATE_WORDS else lexicon().get(rest)
    if means and len(means) == 1 and means[0] in STATE_WORDS and means[0] != "clean":
        return [_Word("not", token, True, True), _Word(means[0], token, True, True)]
    return None


def _normalise(tokens: list[str], vocab: _Vocab) -> list[_Word]:
    """Join multiword names ("tea bag" → tea_bag), reduce plurals and -ed forms. Typos are corrected later, by
    the role a word has in the description (an object word or a container word)."""
    out: list[_Word] = []
    lex, longest = lexicon(), longest_entry()
    i = 0
    while i < len(tokens):
        joined = None
        for n in (3, 2):  # longest first: "piece of cloth", then "tea bag", "counter top", "toggled off"
            if joined is None and i + n <= len(tokens):
                parts = tokens[i:i + n]
                for sep in ("_", "", "-"):
                    w = sep.join(parts)
                    hit = w if w in vocab.words else _stem(w, vocab.words)
                    if hit is not None:
                        joined = (hit, " ".join(parts), n)
                        break
        if joined:
            out.append(_Word(joined[0], joined[1], True))
            i += joined[2]
            continue
        multi = _from_lexicon(tokens, i, vocab, lex, longest, single=False)  # "trash can", "turned on"
        if multi is not None:
            out += multi[0]
            i += multi[1]
            continue
        t = tokens[i]
        if t in vocab.words or t in FUNCTION_WORDS or t in "()#," or t.isdigit():
            out.append(_Word(t, t, True))
            i += 1
            continue
        one = _from_lexicon(tokens, i, vocab, lex, 1, single=True) or ((_un_state(t), 1) if _un_state(t) else None)
        i += 1
        if one is not None:
            out += one[0]
            continue
        stem = _stem(t, vocab.words)
        out.append(_Word(stem, t, True) if stem is not None else _Word(t, t, False))
    return out


class _Reader:
    """One pass over a description's words (state kept in the instance; one instance per sentence)."""

    def __init__(self, words: list[_Word], world: World | None, vocab: _Vocab):
        self.words, self.world, self.vocab = words, world, vocab
        self.object_words = frozenset(set(vocab.categories) | set(STATE_WORDS) | set(COLORS) | set(SIZES)
                                      | {"not"})
        self.container_words = frozenset(vocab.containers | set(COLORS) | set(SIZES))
        self.states: dict[str, object] = {}
        self.categories: list[tuple[str, str]] = []
        self.positions: list[tuple[str, str]] = []
        self.skipped: list[str] = []
        self.corrected: list[tuple[str, str]] = []
        self.dropped: list[str] = []
        self.conflict: set[str] = set()
        self.translated: list[tuple[str, str]] = []
        last = None
        for w in words:
            if w.lexicon:
                if last is not None and last[0] == w.written:
                    last = (w.written, last[1] + " " + w.text)
                    self.translated[-1] = last
                else:
                    last = (w.written, w.text)
                    self.translated.append(last)
            else:
                last = None

    def word(self, i: int, role: str) -> str:
        """The word at i as read in a role ('object' | 'container'): an unknown word is corrected to the one
        word of that role (or function word) close enough to it, else returned as written (still unknown)."""
        w = self.words[i]
        if w.known:
            return w.text
        targets = self.object_words if role == "object" else self.container_words
        fix = _correct(w.text, targets)
        return fix if fix is not None else w.text

    def unknown(self, i: int, role: str) -> bool:
        return not self.words[i].known and self.word(i, role) == self.words[i].text

    def note_fix(self, i: int, role: str) -> None:
        w = self.words[i]
        if not w.known and self.word(i, role) != w.text:
            self.corrected.append((w.written, self.word(i, role)))

    def label_ahead(self, i: int) -> bool:
        """Do size/colour/unknown words from i lead to an id label "(box 1)"? (a container phrase without a
        preposition: "the snack frmo the large trya (tray 1)")"""
        j = i
        while j < len(self.words) and (self.word(j, "container") in COLORS + SIZES
                                       or self.unknown(j, "container")
                                       or self.word(j, "container") in self.vocab.containers):
            j += 1
        return j > i and j < len(self.words) and self.words[j].text == "("

    def container_phrase(self, j: int, why: str) -> int:
        """Read size/colour words, a container word and its id from j; record the position. Returns the next
        index. `why` names what introduced the phrase (for the dropped note)."""
        n = len(self.words)
        size = color = ctype = None
        unknown: list[str] = []
        while j < n:
            w = self.word(j, "container")
            if w in COLORS:
                color = w
            elif w in SIZES:
                size = w
            elif w in self.vocab.containers:
                self.note_fix(j, "container")
                ctype = w
                j += 1
                break
            elif w in (",", "and"):
                pass
            elif self.unknown(j, "container"):
                unknown.append(self.words[j].written)
            else:
                break
            j += 1
        cid = None
        if j < n and (self.words[j].text in ("(", "#", "number", "no", ",") or self.words[j].text.isdigit()):
            k = j
            label_type = None
            while k < n and (self.words[k].text in ("(", "#", "number", "no", ",")
                             or self.word(k, "container") in self.vocab.containers):
                if self.word(k, "container") in self.vocab.containers:
                    label_type = self.word(k, "container")
                    self.note_fix(k, "container")
                k += 1
            if k < n and self.words[k].text.isdigit():
                cid = int(self.words[k].text)
                k += 1
                while k < n and self.words[k].text == ")":
                    k += 1
                if ctype is None:
                    ctype = label_type
                elif label_type is not None and label_type != ctype:
                    self.dropped.append(f"position: {ctype!r} with the id of a {label_type!r}")
                    self.skipped += unknown
                    return k
                j = k
        self.skipped += unknown
        if ctype is None:
            self.dropped.append(f"position: no container word ({' '.join(unknown) or 'nothing'} after {why!r})")
            return j
        # size / colour right after a receptacle container ("package 2, the large blue one")
        k, after = j, []
        while k < n and self.words[k].text in COLORS + SIZES + (",", "the", "a", "and"):
            after.append(self.words[k].text)
            k += 1
        if self.world is None:
            got = _domain_container(ctype, cid, why, self.dropped)
            if got is None:
                return j
            (relation, name), used_after = got, False
        else:
            got = _resolve_container(self.world, ctype, cid, size, color, after, self.dropped)
            if got is None:
                return j
            name, used_after = got
            relation = self.world[name].child_relation
        if self.positions and self.positions[-1][1] != name:
            self.conflict.add("position")
        self.positions.append((relation, name))
        return k if used_after else j

    def state(self, w: str, negate: str | None) -> None:
        if negate is not None and (negate not in INVERTING or w in COLORS or w in SIZES):
            self.dropped.append(f"{w!r} after {negate!r}")  # "the other red one", "not red": not read
            return
        if w in COLORS or w in SIZES:
            key, value = ("color" if w in COLORS else "size"), w
        else:
            key, value = STATE_WORDS[w]
            if negate is not None:
                if key == CLEAN:
                    self.dropped.append(f"'clean' after {negate!r}")
                    return
                value = not value
        if key in self.states and self.states[key] != value:
            self.conflict.add(key)
        self.states[key] = value

    def read(self, start: int) -> None:
        negate: str | None = None  # the negating word in force (until the next content word)
        last_negated: str | None = None  # the inverting word of the state word just read, if any
        i, n = start, len(self.words)
        while i < n:
            w = self.word(i, "object")
            if w in PREPOSITIONS or (w in COLORS + SIZES or self.unknown(i, "object")) and self.label_ahead(i) \
                    or w == "(":
                before = len(self.positions)
                if w in PREPOSITIONS:
                    self.note_fix(i, "object")
                    j = i
                    while j < n and (self.word(j, "object") in PREPOSITIONS
                                     or self.words[j].text in ("top", "of", "the", "a")):
                        j += 1
                    i = max(self.container_phrase(j, self.words[i].written), i + 1)  # always move on
                else:  # an object named by its id label without a preposition: the thing itself or where it
                    i = max(self.container_phrase(i, "("), i + 1)  # is? ("the large red box (box 0)")
                    if len(self.positions) > before:
                        del self.positions[before:]
                        self.dropped.append("an id label without a preposition: the object or its container?")
                if negate is not None and len(self.positions) > before:
                    del self.positions[before:]  # "not in the cabinet": no position is read
                    self.dropped.append(f"position after {negate!r}")
                negate = None
                continue
            if w in NEGATING:
                negate = w
                i += 1
                continue
            if w in ("or", "nor") and last_negated is not None and i + 1 < n \
                    and self.word(i + 1, "object") in STATE_WORDS:
                negate = last_negated  # "not frozen or sliced", "neither cooked nor frozen": both negated
                i += 1
                continue
            last_negated = None
            if w in STATE_WORDS or w in COLORS or w in SIZES:
                self.note_fix(i, "object")
                if negate in INVERTING and w in STATE_WORDS:
                    last_negated = negate
                self.state(w, negate)
                negate = None
            elif w in self.vocab.categories:
                self.note_fix(i, "object")
                if negate is not None:
                    self.dropped.append(f"category {w!r} after {negate!r}")
                else:
                    self.categories.append(self.vocab.categories[w])
                negate = None
            elif self.unknown(i, "object"):
                self.skipped.append(self.words[i].written)
                negate = None
            i += 1

    def utterance(self) -> Utterance:
        for key in sorted(self.conflict - {"position"}):
            self.states.pop(key, None)
            self.dropped.append(f"{key}: contradicting words")
        position = None
        if "position" in self.conflict:
            self.dropped.append("position: two different containers")
        elif self.positions:
            position = self.positions[0]
        if CLEAN in self.states and ("dusty" in self.states or "stained" in self.states):
            self.states.pop(CLEAN)
            self.dropped.append("clean: contradicts dusty/stained")
        category = level = None
        other: tuple[str, ...] = ()
        names = set(self.categories)
        if len(names) > 1:
            self.dropped.append("category: " + ", ".join(sorted(c for _, c in names)) + ": more than one")
        elif names:
            level, category = next(iter(names))
            if self.world is None:  # no scene: the domain's words, nothing checked
                if level == "subclass" and _domain_types().get(category) is not None:
                    other = ("type",)
                scene = None
            else:
                scene = [o for o in self.world if not o.is_location]
                if level == "subclass" and any(o.type == category for o in scene):
                    other = ("type",)  # "box": a subclass and a type, as the strict parser reads it
            if scene is not None and level != "class" and not any(
                    (o.subclass if level == "subclass" else o.type) == category for o in scene):
                self.dropped.append(f"category {category!r}: nothing of it in the scene")
                category = level = None
                other = ()
        rel, cont = position if position is not None else (None, None)
        return Utterance(category, level, rel, cont, tuple(self.states.items()), other)


def read_leniently(text: str, world: World | None) -> LenientReading | None:
    """Read what can be read of a request; None when no object of `world` fits what was read (with no world,
    against the domain's words alone: never None)."""
    if not isinstance(text, str):
        raise TypeError(f"a sentence is a string, got {type(text).__name__}")
    vocab = _scene_vocab(world)
    words = _normalise(_tokens(text), vocab)
    reader = _Reader(words, world, vocab)
    # 1. the description starts at the first determiner (or demonstrative); opening words are skipped
    start = next((i for i in range(len(words))
                  if reader.word(i, "object") in DETERMINERS + DEMONSTRATIVES), None)
    demonstrative = start is not None and reader.word(start, "object") in DEMONSTRATIVES
    if demonstrative:  # "that one on the sofa": what follows the demonstrative still describes it
        start += 1
        if start < len(words) and words[start].text in ("thing", "things"):
            start += 1  # "that thing over there": the everyday "thing" (any object), not the class THING
    # a fronted position before the description ("From package 2, the clean one"): read from its preposition
    first_prep = next((i for i in range(len(words)) if reader.word(i, "object") in PREPOSITIONS), None)
    if first_prep is not None and (start is None or first_prep < start):
        start = first_prep
    if start is None:
        start = 0
    elif start > 0 and reader.word(start - 1, "object") in PREPOSITIONS + NEGATING:
        start -= 1  # "in the cabinet, the clean one"; "anything but the book"
    reader.read(start)
    utt = reader.utterance()
    if world is not None and not literal_objects(utt, world):
        return None
    return LenientReading(utt, tuple(reader.skipped), tuple(reader.corrected), tuple(reader.dropped),
                          tuple(reader.translated))


#: a receptacle's relation read from the preposition when there is no scene to say which way it holds things
_PREPOSITION_RELATION = {"in": "inside", "inside": "inside", "within": "inside", "into": "inside",
                         "on": "ontop", "onto": "ontop", "atop": "ontop"}


@lru_cache(maxsize=1)
def _domain_types() -> dict[str, str]:
    from ..logic import load_domain
    return dict(load_domain().type_subclass)


def _domain_container(ctype: str, cid: int | None, why: str, dropped):
    """A container phrase without a scene: (relation, name) or None (dropped: which way it holds things)."""
    from ..logic import load_domain
    name = ctype if cid is None else f"{ctype}#{cid}"
    if why == DESTINATION:
        return None, name  # a destination needs no relation: the move puts the object in or on it
    relation = load_domain().locations.get(ctype) or _PREPOSITION_RELATION.get(why)
    if relation is None:
        dropped.append(f"position: {why!r} the {ctype}: whether things are in or on it is the scene's")
        return None
    return relation, name


#: what `read_destination` passes as the phrase's preposition (no relation is read)
DESTINATION = "destination"


def read_destination(text: str, world: World | None) -> tuple[str | None, tuple[str, ...], tuple[str, ...]]:
    """The object a destination phrase names ("the fridge", "the large red box (box 1)", "box 1"), read as a
    container phrase is: (name or None, words skipped, constraints dropped). With a world the name is the scene
    object's (None when it is unknown, missing or ambiguous); without one the type (and id), as written."""
    vocab = _scene_vocab(world)
    words = _normalise(_tokens(text), vocab)
    reader = _Reader(words, world, vocab)
    j = 0
    while j < len(words) and words[j].text in DETERMINERS:
        j += 1
    reader.container_phrase(j, DESTINATION)
    name = reader.positions[0][1] if reader.positions else None
    return name, tuple(reader.skipped), tuple(reader.dropped)


def _resolve_container(world: World, ctype: str, cid: int | None, size, color, after, dropped):
    """The scene object a container phrase names, or None (dropped: unknown, missing, ambiguous, contradicted).
    Returns (name, whether the size/colour words after it were used for it)."""
    if cid is not None:
        name = f"{ctype}#{cid}"
        if name not in world:
            dropped.append(f"position: no {name} in the scene")
            return None
        cands = [name]
    elif ctype in world:
        cands = [ctype]
    else:
        cands = list(world.of_type(ctype))
    if not cands:
        dropped.append(f"position: no {ctype} in the scene")
        return None
    fits = [n for n in cands if (size is None or world[n].states.get("size") == size)
            and (color is None or world[n].states.get("color") == color)]
    if not fits:
        dropped.append(f"position: no {' '.join(x for x in (size, color, ctype) if x)} in the scene")
        return None
    used_after = False
    after_size = next((w for w in after if w in SIZES), None)
    after_color = next((w for w in after if w in COLORS), None)
    if (after_size or after_color) and not world[fits[0]].is_location:
        narrowed = [n for n in fits if (after_size is None or world[n].states.get("size") == after_size)
                    and (after_color is None or world[n].states.get("color") == after_color)]
        if narrowed:
            fits, used_after = narrowed, True
    if len(fits) > 1:
        dropped.append(f"position: {ctype!r} names {len(fits)} objects")
        return None
    obj = world[fits[0]]
    if obj.child_relation is None:
        dropped.append(f"position: {obj.name} holds nothing")
        return None
    return obj.name, used_after
