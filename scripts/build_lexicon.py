"""Build the domain's lexicon (domains/handmethat/lexicon.json) from WordNet 3.0: everyday words for the domain's
words, for the fallback reader (language/lenient.py reads only the built file; no runtime dependency).

Source: the WordNet 3.0 database files of Debian's ``wordnet-base`` package (``apt-get install wordnet-base``:
/usr/share/wordnet/{index,data}.{noun,adj}, noun.exc). WordNet 3.0 (c) Princeton University, WordNet licence.

What it takes, per domain word (types, subclasses, classes and locations of domains/handmethat; the benchmark's
state words, colours and sizes), from the WordNet sense chosen for it:

- nouns: the sense is the most frequent one that is an artifact or a food (``mouse``: the device, not the
  animal). Words taken: the sense's other lemmas (synonyms: ``couch`` = sofa), the lemmas of its direct hyponyms
  (a kind of it, read as it: ``fridge`` = refrigerator; wider than what was said, never narrower) and, for types,
  the lemmas of its direct hypernyms, read as the smallest domain category (at least a subclass) holding every
  domain type under that hypernym (``garment`` → clothing); a word that would name two different domain words
  is read as their smallest common category, or not at all if that is not a class other than a location
  (an ambiguous word widens the reading, never narrows it);
- plurals of every domain noun and of every word above (regular English rules and WordNet's noun.exc:
  ``knives`` = knife);
- adjectives: the lemmas of the word's most frequent adjective sense (``big`` = large) and of its antonyms,
  read as the negated state (``raw`` = uncooked; ``not dusty`` where the benchmark has no word for it).

Task words (the ``tasks`` and ``destinations`` sections, read by language/lenient_task.py): the benchmark's own
request verbs (its templates: ``hand me``, ``put``, ``move``, each change_state verb of domains/handmethat/tasks.json
with its particle: ``toggle on``, ``slice up``, ``soak``), then HAND_TASKS (everyday verbs; WordNet's verb senses
are too coarse for them: its first sense of "slice" is "slit", of "soak" a bare lemma), each with its -s and -ing
forms (regular English rules; WordNet's verb.exc for the irregular ones it lists); a two-word verb may be split by
its object ("turn the lamp on"). ``destinations``: the words before a move's destination (``to``, ``into``,
``on top of``) and the ones that leave it unsaid (``over there``, ``here``).

Then the HAND entries below (marked ``"how": "hand"`` in the file) and the HAND_REJECT words (noisy WordNet
entries a person would not use so; dropped). Words that are already domain words or the reader's function words
are never redefined.

    python3 scripts/build_lexicon.py [--wordnet /usr/share/wordnet] [--out domains/handmethat/lexicon.json]
"""
from __future__ import annotations

import argparse
import json
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from symbolic_fiser.language.lenient import FUNCTION_WORDS  # noqa: E402
from symbolic_fiser.language.parser import STATE_WORDS  # noqa: E402
from symbolic_fiser.language.utterance import COLORS, SIZES  # noqa: E402
from symbolic_fiser.logic import load_domain  # noqa: E402

#: hand additions: everyday words WordNet does not relate to the domain word the way people use them
HAND = {
    "dirty": "dusty",  # "clean" is not-dusty or not-stained; stained is a location-only state, so for an object
    "grimy": "dusty",  # (locations are never referents) dirty = dusty
    "filthy": "dusty",
    "spotless": "clean",
    "wet": "soaked", "soggy": "soaked", "drenched": "soaked", "sopping": "soaked", "dry": "not soaked",
    "raw": "uncooked",  # WordNet's everyday sense of "raw" is "untreated"; its antonym-of-cooked sense is this one
    "cut": "sliced", "chopped": "sliced", "diced": "sliced", "uncut": "unsliced", "whole": "unsliced",
    "thawed": "unfrozen", "defrosted": "unfrozen",
    "shut": "closed", "opened": "open", "unopened": "closed",
    # the benchmark writes toggled=True as "toggled-off" and toggled=False as "toggled-on" (sic): the everyday
    # words follow its surface words
    "switched on": "toggled-on", "turned on": "toggled-on", "switched off": "toggled-off",
    "turned off": "toggled-off",
    "tiny": "small", "huge": "large",
    "fridge": "refrigerator", "freezer": "refrigerator", "cupboard": "cabinet", "couch": "sofa",
    "counter": "countertop", "tub": "bathtub", "bin": "ashcan", "trash can": "ashcan", "garbage can": "ashcan",
    "stocking": "xmas_stocking", "christmas stocking": "xmas_stocking", "christmas tree": "xmas_tree",
    "toy": "plaything", "toys": "plaything", "shoes": "footwear",  # "the shoes": people's word for footwear
    "container": "receptacle", "containers": "receptacle",
    "dishes": "tableware",  # "the dishes": people's word for tableware (as "shoes" for footwear)
    "covered in dust": "dusty", "something to eat": "food", "something to drink": "drink",
    "veggie": "vegetable", "veggies": "vegetable", "beverage": "drink",
    "device": "tool", "gadget": "tool", "devices": "tool", "gadgets": "tool",
    "stuff": "", "item": "", "items": "", "object": "", "objects": "",  # any object: no category (widens)
}
#: everyday request verbs: phrase -> (kind, change_state verb or None); bring-me verbs so that "get me the X"
#: is read as a bring-me request before any later word
HAND_TASKS = {
    "give": ("bring_me", None), "hand": ("bring_me", None), "bring": ("bring_me", None),
    "pass": ("bring_me", None), "get": ("bring_me", None), "grab": ("bring_me", None),
    "fetch": ("bring_me", None), "hand over": ("bring_me", None),
    "put": ("move_to", None), "move": ("move_to", None), "place": ("move_to", None), "set": ("move_to", None),
    "put away": ("move_to", None), "stick": ("move_to", None), "drop": ("move_to", None),
    "slice": ("change_state", "slice"), "cut": ("change_state", "slice"), "cut up": ("change_state", "slice"),
    "chop": ("change_state", "slice"), "chop up": ("change_state", "slice"), "dice": ("change_state", "slice"),
    "heat": ("change_state", "heat"), "warm": ("change_state", "heat"), "warm up": ("change_state", "heat"),
    "cook": ("change_state", "heat"), "microwave": ("change_state", "heat"),
    "cool": ("change_state", "cool"), "cool down": ("change_state", "cool"), "chill": ("change_state", "cool"),
    "freeze": ("change_state", "cool"),
    "soak": ("change_state", "soak"), "wet": ("change_state", "soak"), "dampen": ("change_state", "soak"),
    "moisten": ("change_state", "soak"), "drench": ("change_state", "soak"),
    "clean": ("change_state", "clean"), "clean up": ("change_state", "clean"), "wash": ("change_state", "clean"),
    "wash up": ("change_state", "clean"), "wipe": ("change_state", "clean"), "wipe down": ("change_state", "clean"),
    "dust": ("change_state", "clean"), "dust off": ("change_state", "clean"), "scrub": ("change_state", "clean"),
    "toggle": ("change_state", "toggle"), "toggle on": ("change_state", "toggle"),
    "turn on": ("change_state", "toggle"), "switch on": ("change_state", "toggle"),
    "power on": ("change_state", "toggle"),
}
#: the words that introduce a move's destination ("said") or leave it unsaid
HAND_DESTINATIONS = {
    "to": "said", "into": "said", "onto": "said", "in": "said", "on": "said", "inside": "said", "in to": "said",
    "on to": "said", "on top of": "said", "over to": "said", "back in": "said", "back on": "said",
    "back into": "said", "back onto": "said", "back to": "said",
    "over there": "unsaid", "there": "unsaid", "here": "unsaid", "over here": "unsaid", "away": "unsaid",
    "somewhere": "unsaid", "somewhere else": "unsaid", "elsewhere": "unsaid",
}
#: WordNet entries dropped by hand (a person would not mean the domain word by them)
HAND_REJECT = {"lounge", "thing", "things", "stuff", "unit", "whole", "part", "piece", "set", "matter", "object",
               "case", "can", "press", "wear", "dress", "cherry", "artefact", "artifact", "pill", "standby",
               "flagship", "wobbler", "facility", "boat", "ship", "yacht", "galley", "bareboat", "merrimac",
               "shrimper", "machine", "device", "utopia", "erewhon", "authority", "capital"}
#: state words whose most frequent WordNet adjective sense is not the benchmark's (soaked: "drunk")
HAND_NO_ADJECTIVE = {"soaked"}


class WordNet:
    """The few parts of the WordNet database files this script needs (nouns and adjectives)."""

    def __init__(self, folder: Path):
        self.folder = folder
        self.index = {p: self._index(folder / f"index.{n}") for p, n in (("n", "noun"), ("a", "adj"))}
        self.data = {p: self._data(folder / f"data.{n}") for p, n in (("n", "noun"), ("a", "adj"))}
        self.verb_exc = defaultdict(list)  # base -> inflected forms (verbs)
        if (folder / "verb.exc").is_file():
            for line in (folder / "verb.exc").read_text(encoding="utf-8").splitlines():
                parts = line.split()
                if len(parts) >= 2:
                    self.verb_exc[parts[1]].append(parts[0])
        self.exc = defaultdict(list)  # base -> inflected forms
        for line in (folder / "noun.exc").read_text(encoding="utf-8").splitlines():
            parts = line.split()
            if len(parts) >= 2:
                self.exc[parts[1]].append(parts[0])

    @staticmethod
    def _index(path: Path) -> dict[str, list[str]]:
        out = {}
        for line in path.read_text(encoding="utf-8").splitlines():
            if line.startswith(" "):
                continue
            f = line.split()
            n_ptr = int(f[3])
            out[f[0]] = f[4 + n_ptr + 2:]  # synset offsets, most frequent sense first
        return out

    @staticmethod
    def _data(path: Path) -> dict[str, tuple[list[str], list[tuple[str, str, str]]]]:
        out = {}
        for line in path.read_text(encoding="utf-8").splitlines():
            if line.startswith(" "):
                continue
            f = line.split(" | ")[0].split()
            n_words = int(f[3], 16)
            words = [f[4 + 2 * i].split("(")[0].lower() for i in range(n_words)]
            k = 4 + 2 * n_words
            n_ptr = int(f[k])
            ptrs = [(f[k + 1 + 4 * i], f[k + 2 + 4 * i], f[k + 4 + 4 * i]) for i in range(n_ptr)]
            out[f[0]] = (words, ptrs)
        return out

    def senses(self, word: str, pos: str) -> list[str]:
        return self.index[pos].get(word, [])

    def lemmas(self, offset: str, pos: str) -> list[str]:
        return self.data[pos][offset][0]

    def related(self, offset: str, pos: str, symbols: tuple[str, ...], word_no: int | None = None) -> list[str]:
        """Synsets related by a pointer symbol; `word_no` (1-based) keeps lexical pointers of that word only."""
        out = []
        for sym, target, srcdst in self.data[pos][offset][1]:
            if sym in symbols and (word_no is None or srcdst == "0000" or int(srcdst[:2], 16) == word_no):
                out.append(target)
        return out

    def closure(self, offset: str, depth: int = 20) -> set[str]:
        seen, frontier = set(), [offset]
        for _ in range(depth):
            frontier = [h for o in frontier for h in self.related(o, "n", ("@", "@i")) if h not in seen]
            seen.update(frontier)
        return seen


def plurals(word: str, wn: WordNet) -> set[str]:
    """English plural forms of a (possibly space-joined) noun: the last word inflected."""
    head, _, last = word.rpartition(" ")
    forms = set(wn.exc.get(last, ()))
    if last.endswith(("s", "x", "z", "ch", "sh")):
        forms.add(last + "es")
    elif last.endswith("y") and len(last) > 1 and last[-2] not in "aeiou":
        forms.add(last[:-1] + "ies")
    else:
        forms.add(last + "s")
    return {(head + " " + f).strip() for f in forms if f != last}


def build(wn: WordNet) -> dict:
    d = load_domain()
    type_sub = {t: s for t, s in d.type_subclass.items() if d.subclass_class[s] != "LOCATION"}
    sub_cls = {s: c for s, c in d.subclass_class.items() if c != "LOCATION"}
    locations = set(d.locations)
    domain_words = set(type_sub) | set(sub_cls) | {c.lower() for c in set(sub_cls.values())} | locations
    state_words = set(STATE_WORDS) | set(COLORS) | set(SIZES)
    reserved = domain_words | state_words | set(FUNCTION_WORDS) | {w.replace("_", " ") for w in domain_words}

    def ancestors(name: str) -> list[str]:  # the name and its coarser domain categories
        if name in type_sub:
            return [name, type_sub[name], sub_cls[type_sub[name]].lower()]
        if name in sub_cls:
            return [name, sub_cls[name].lower()]
        return [name]

    def lca(names: set[str]) -> str | None:
        if len(names) == 1:
            return next(iter(names))
        if names & locations:
            return None  # a location and something else (or two locations): not read
        chains = [ancestors(n) for n in names]
        common = [a for a in chains[0] if all(a in c for c in chains[1:])]
        return common[0] if common else None

    anchors = {wn.senses("artifact", "n")[0]} | set(wn.senses("food", "n")[:2])

    def noun_sense(name: str) -> str | None:
        for off in wn.senses(name, "n"):
            if wn.closure(off) & anchors:
                return off
        return None

    def first_sense(lemma: str, offset: str, pos: str) -> bool:
        """Is `offset` the most frequent sense of a one-word lemma (its everyday meaning)? An adjective that is
        also the everyday word for an artifact or a food (``cherry``) is not taken either. Multiword lemmas
        (``tennis shoe``) are not ambiguous enough to need it."""
        if "_" in lemma:
            return True
        if wn.senses(lemma, pos)[:1] != [offset]:
            return False
        return pos != "a" or not any(wn.closure(o) & anchors for o in wn.senses(lemma, "n")[:1])

    found: dict[str, dict[str, str]] = defaultdict(dict)  # word -> {domain word: how}
    senses = {}
    for name in sorted(domain_words):
        off = noun_sense(name)
        if off is None:
            continue
        senses[name] = off
        for lem in wn.lemmas(off, "n"):
            if first_sense(lem, off, "n"):
                found[lem.replace("_", " ")].setdefault(name, f"wordnet synonym of {name} (noun {off})")
        for hyp in wn.related(off, "n", ("~", "~i")):
            for lem in wn.lemmas(hyp, "n"):
                if first_sense(lem, hyp, "n"):
                    found[lem.replace("_", " ")].setdefault(name, f"wordnet hyponym of {name} (noun {hyp})")
    under: dict[str, set[str]] = defaultdict(set)  # hypernym synset -> domain types directly under it
    for t in type_sub:
        if t in senses:
            for h in wn.related(senses[t], "n", ("@", "@i")):
                under[h].add(t)
    for h, types in under.items():
        target = lca(types)
        if target is None:
            continue
        if target in type_sub:
            target = type_sub[target]  # a hypernym word is read at least as the subclass
        for lem in [x for x in wn.lemmas(h, "n") if first_sense(x, h, "n")]:
            found[lem.replace("_", " ")].setdefault(target, f"wordnet hypernym of {', '.join(sorted(types))} "
                                                            f"(noun {h})")
    words: dict[str, dict[str, str]] = {}
    for w, targets in sorted(found.items()):
        target = lca(set(targets))
        how = "; ".join(targets[t] for t in sorted(targets))
        if target is None:
            continue
        words[w] = {"means": target, "how": how}
    # adjectives: state words, colours, sizes
    negation = {}  # a state word -> the benchmark's word for its negation
    for wd, (key, value) in STATE_WORDS.items():
        for other, (k2, v2) in STATE_WORDS.items():
            if k2 == key and v2 != value and isinstance(value, bool):
                negation[wd] = other
    for wd in sorted(state_words - {"not soaked", "toggled-on", "toggled-off", "clean"} - HAND_NO_ADJECTIVE):
        senses_a = wn.senses(wd, "a")
        if not senses_a:
            continue
        off = senses_a[0]
        lems = wn.lemmas(off, "a")
        for lem in lems:
            if first_sense(lem, off, "a"):
                words.setdefault(lem.replace("_", " "), {"means": wd,
                                                         "how": f"wordnet synonym of {wd} (adj {off})"})
        word_no = lems.index(wd) + 1 if wd in lems else None
        neg = negation.get(wd, None if wd in COLORS + SIZES else f"not {wd}")
        if neg is None:
            if wd in SIZES:
                neg = next(s for s in SIZES if s != wd)
            else:
                continue
        for ant in wn.related(off, "a", ("!",), word_no):
            for lem in [x for x in wn.lemmas(ant, "a") if first_sense(x, ant, "a")]:
                words.setdefault(lem.replace("_", " "), {"means": neg, "how": f"wordnet antonym of {wd} (adj {ant})"})
    # drop what a person would not say so, and never redefine a domain or function word
    words = {w: v for w, v in words.items()
             if w not in reserved and w not in HAND_REJECT and len(w) >= 3 and w.replace(" ", "").isalpha()
             and w.count(" ") <= 2}
    # plurals (of the domain's nouns and of the nouns above)
    for w, v in list(words.items()):
        if v["how"].startswith("wordnet") and "(noun" in v["how"]:
            for p in plurals(w, wn):
                if p not in reserved and p not in words and p not in HAND_REJECT:
                    words[p] = {"means": v["means"], "how": f"plural of {w}"}
    for name in sorted(domain_words):
        spoken = name.replace("_", " ")
        for p in plurals(spoken, wn):
            if p not in reserved and p not in words:
                words[p] = {"means": name, "how": f"plural of {name}"}
    for w, m in HAND.items():
        words[w] = {"means": m, "how": "hand"}
    for w, m in HAND.items():
        if m in domain_words:  # a hand noun's plurals ("couches")
            for p in plurals(w, wn):
                if p not in reserved and p not in HAND:
                    words[p] = {"means": m, "how": f"plural of {w} (hand)"}
    tasks, destinations = build_tasks(wn)
    return {"description": "Everyday words for the HandMeThat domain's words, read by the fallback reader "
                           "(language/lenient.py, language/lexicon.py). 'means' is a domain word, a benchmark "
                           "state word, 'not STATE', or '' (any object: no category). Built by "
                           "scripts/build_lexicon.py; do not edit by hand (edit HAND / HAND_REJECT there).",
            "source": "WordNet 3.0 (Princeton University), database files of Debian package wordnet-base "
                      "(/usr/share/wordnet); English plural rules and WordNet noun.exc; hand entries marked "
                      "'how': 'hand'",
            "words": dict(sorted(words.items())),
            "tasks_description": "Request verbs (language/lenient_task.py): 'kind' the task kind, 'verb' the "
                                 "change_state verb; a two-word verb may be split by its object ('turn the lamp "
                                 "on'). 'destinations': the words before a move's destination ('said') or that "
                                 "leave it unsaid.",
            "tasks": tasks, "destinations": destinations}


def verb_forms(phrase: str, wn: "WordNet | None") -> set[str]:
    """The -s and -ing forms of a (possibly two-word) verb phrase: the first word inflected."""
    first, _, rest = phrase.partition(" ")
    forms = set()
    irregular = wn.verb_exc.get(first, ()) if wn is not None else ()
    forms.update(f for f in irregular if f.endswith("ing"))
    if first.endswith(("s", "x", "z", "ch", "sh")):
        forms.add(first + "es")
    else:
        forms.add(first + "s")
    vowels = "aeiou"
    syllables = sum(1 for i, ch in enumerate(first) if ch in vowels and (i == 0 or first[i - 1] not in vowels))
    if any(f.endswith("ing") for f in irregular):
        pass
    elif first.endswith("e") and not first.endswith("ee"):
        forms.add(first[:-1] + "ing")
    elif (syllables == 1 and len(first) >= 3 and first[-1] not in vowels + "wxy" and first[-2] in vowels
          and first[-3] not in vowels):
        forms.add(first + first[-1] + "ing")  # put -> putting, chop -> chopping, scrub -> scrubbing
    else:
        forms.add(first + "ing")
    return {(f + " " + rest).strip() for f in forms}


def build_tasks(wn: "WordNet | None") -> tuple[dict, dict]:
    """The ``tasks`` and ``destinations`` sections: the benchmark's request verbs, HAND_TASKS and their forms."""
    tasks_file = json.loads((ROOT / "domains" / "handmethat" / "tasks.json").read_text(encoding="utf-8"))
    base: dict[str, dict] = {}
    for phrase in ("hand me", "bring me", "give me"):
        base[phrase] = {"kind": "bring_me", "how": "benchmark template"}
    for phrase in ("put", "move"):
        base[phrase] = {"kind": "move_to", "how": "benchmark template"}
    for verb, v in tasks_file["verbs"].items():
        phrase = (verb + " " + v["particle"]).strip()
        base[phrase] = {"kind": "change_state", "verb": verb, "how": "benchmark template"}
    for phrase, (kind, verb) in HAND_TASKS.items():
        base.setdefault(phrase, {"kind": kind, **({"verb": verb} if verb else {}), "how": "hand"})
    tasks = dict(base)
    for phrase, v in base.items():
        if phrase.endswith(" me"):
            continue
        for f in sorted(verb_forms(phrase, wn)):
            tasks.setdefault(f, {**{k: x for k, x in v.items() if k != "how"}, "how": f"form of {phrase}"})
    destinations = {w: {"means": m, "how": "hand"} for w, m in HAND_DESTINATIONS.items()}
    return dict(sorted(tasks.items())), dict(sorted(destinations.items()))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--wordnet", default="/usr/share/wordnet")
    ap.add_argument("--out", default=str(ROOT / "domains" / "handmethat" / "lexicon.json"))
    args = ap.parse_args(argv)
    folder = Path(args.wordnet)
    if not (folder / "data.noun").is_file():
        print(f"no WordNet database in {folder} (apt-get install wordnet-base)", file=sys.stderr)
        return 2
    lex = build(WordNet(folder))
    Path(args.out).write_text(json.dumps(lex, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    print(f"{len(lex['words'])} words -> {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
