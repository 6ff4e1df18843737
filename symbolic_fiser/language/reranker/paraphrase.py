"""Paraphrases of the benchmark's templated sentences: other openings, synonyms, word orders, small typos.

`paraphrase(sentence, rng)` rewrites "Please give me the dusty book in the box." into e.g. "Could you pass me the
book in the box that is dirty?" or "I need the dsuty volume inside the box.". Deterministic for a seeded
``random.Random`` (or an int seed). The tables below are the whole vocabulary of changes:

- `OPENINGS`: politeness and verb forms (the benchmark's openings carry no information, spec section 5.7);
- `CATEGORY_SYNONYMS`: class, subclass and type words (checked in the tests never to be another type's name);
- `STATE_SYNONYMS`: state, colour and size words (``toggled-off``, which the benchmark writes for toggled True,
  is paraphrased as the surface word says);
- `THAT_FORMS`: the bare "that";
- word orders: adjectives shuffled, joined by commas or "and", moved into a relative clause ("the book that is
  dusty"), position before or after the relative clause, "in"/"inside", "on"/"on top of";
- typos (`TYPO_KINDS`): swap two neighbouring letters, drop a letter, double a letter, hit a QWERTY neighbour
  (`KEYBOARD_NEIGHBOURS`), at most `max_typos` per sentence, only in words of 4 letters or more.

A sentence that is not in the benchmark's shape keeps its structure and gets only word substitutions and typos.
"""
from __future__ import annotations

import random
import re

POLITE = ("", "please ", "can you ", "could you ", "would you ", "will you ", "hey, ", "excuse me, ")
VERBS = ("hand me", "bring me", "give me", "pass me", "get me", "fetch me", "grab me", "bring over")
#: Opening templates; {p} politeness, {v} verb, {d} the description.
OPENINGS = ("{p}{v} {d}", "{p}{v} {d}", "{p}{v} {d}", "{v} {d}, please", "i need {d}", "i want {d}",
            "i would like {d}", "{d}, please", "could i have {d}", "may i get {d}")

CATEGORY_SYNONYMS: dict[str, tuple[str, ...]] = {
    # classes
    "thing": ("item", "object"), "tool": ("implement", "instrument"), "food": ("foodstuff", "edible"),
    "receptacle": ("container", "holder"), "location": ("place", "spot"),
    # subclasses
    "paper_product": ("paper product", "paper"), "building_materials": ("building material", "construction material"),
    "electrical_device": ("electrical device", "electronic device", "gadget"),
    "electric_equipment": ("electric equipment", "electronics", "office machine"), "metal_tool": ("metal tool",),
    "writing_tool": ("writing tool", "writing implement"), "piece_of_cloth": ("piece of cloth", "cloth"),
    "cleaning_tool": ("cleaning tool", "cleaning implement"), "cleansing": ("cleanser", "cleaning product"),
    "illumination_tool": ("light", "light source"), "decoration": ("ornament", "decor"),
    "footwear": ("footgear",), "headwear": ("headgear",), "clothing": ("clothes", "garment"),
    "plaything": ("toy",), "vegetable": ("veggie", "veg"), "drink": ("beverage",),
    "protein": ("protein food", "source of protein"), "flavorer": ("seasoning", "condiment", "flavoring"),
    "baked_food": ("baked good", "baked food", "pastry"), "snack": ("snack food", "treat"),
    "prepared_food": ("prepared food", "ready meal", "meal"), "tableware": ("dishware", "crockery"),
    "utensil": ("cookware",), "furniture": ("piece of furniture",), "toiletry": ("toiletries", "bathroom item"),
    "cutlery": ("silverware", "flatware"),
    # types and locations
    "hardback": ("hardcover",), "book": ("volume",), "newspaper": ("news paper", "gazette"),
    "notebook": ("journal", "notepad"), "sunglass": ("sunglasses", "shades"), "gym_shoe": ("sneaker", "trainer"),
    "facsimile": ("fax", "fax machine"), "catsup": ("ketchup",), "pop": ("soda",), "chip": ("crisps", "chips"),
    "hamburger": ("burger",), "earphone": ("earbud", "earphones"), "headset": ("headphones",),
    "jewelery": ("jewelry", "jewellery"), "apparel": ("outfit",), "sweater": ("jumper", "pullover"),
    "xmas_tree": ("christmas tree",), "xmas_stocking": ("christmas stocking",),
    "ashcan": ("trash can", "garbage can", "bin"), "duffel_bag": ("duffel bag", "holdall"),
    "tea_bag": ("tea bag", "teabag"), "vegetable_oil": ("vegetable oil", "cooking oil"),
    "carving_knife": ("carving knife",), "scrub_brush": ("scrub brush", "scrubber"), "hand_towel": ("hand towel",),
    "dishtowel": ("tea towel", "kitchen towel"), "vacuum": ("vacuum cleaner", "hoover"), "caldron": ("cauldron",),
    "highchair": ("booster",), "refrigerator": ("fridge",), "countertop": ("counter", "worktop"),
    "cabinet": ("cupboard",), "bathtub": ("tub", "bath"), "sofa": ("couch", "settee"), "floor": ("ground",),
    "toilet": ("loo", "lavatory"), "pool": ("swimming pool",), "stove": ("cooker", "range"),
}
STATE_SYNONYMS: dict[str, tuple[str, ...]] = {
    "dusty": ("dirty", "dust-covered", "grimy"), "stained": ("spotted", "soiled"), "clean": ("spotless", "cleaned"),
    "open": ("opened", "ajar"), "closed": ("shut", "unopened"), "cooked": ("done", "well-cooked"),
    "uncooked": ("raw", "not cooked"), "frozen": ("iced", "frozen-solid"), "unfrozen": ("thawed", "defrosted"),
    "sliced": ("cut", "chopped"), "unsliced": ("whole", "uncut"), "soaked": ("wet", "drenched", "soggy"),
    "not soaked": ("dry", "unsoaked"), "toggled-off": ("switched-off", "turned off"),
    "toggled-on": ("switched-on", "turned on"), "red": ("reddish", "crimson"), "green": ("greenish",),
    "blue": ("bluish", "navy"), "large": ("big", "huge"), "small": ("little", "tiny"),
}
THAT_FORMS = ("that", "that one", "this", "this one", "it", "the one")
RELATIONS = {"in": ("in", "inside", "from"), "on": ("on", "on top of", "from")}
TYPO_KINDS = ("swap", "drop", "double", "neighbour")
KEYBOARD_NEIGHBOURS: dict[str, str] = {
    "q": "wa", "w": "qes", "e": "wrd", "r": "etf", "t": "ryg", "y": "tuh", "u": "yij", "i": "uok", "o": "ipl",
    "p": "ol", "a": "qsz", "s": "adwx", "d": "sefc", "f": "drgv", "g": "fthb", "h": "gyjn", "j": "hukm",
    "k": "jil", "l": "kop", "z": "ax", "x": "zsc", "c": "xdv", "v": "cfb", "b": "vgn", "n": "bhm", "m": "nj",
}
_NO_TYPO = frozenset({"please", "that", "this", "could", "would", "excuse", "bring", "give", "hand", "pass",
                      "fetch", "grab", "need", "want", "like", "have", "over"})

_OPENING_RE = re.compile(r"^(?:(?:please|can you|could you) )?(?:hand|bring|give) me (.*)$")
_DESC_RE = re.compile(r"^the (.+?)(?: (in|on) the (.+))?$")


def _pick(rng: random.Random, options):
    return options[rng.randrange(len(options))]


def _category(word: str, rng: random.Random) -> str:
    if word in CATEGORY_SYNONYMS and rng.random() < 0.6:
        return _pick(rng, CATEGORY_SYNONYMS[word])
    if "_" in word and rng.random() < 0.5:
        return word.replace("_", " ")
    return word


def _state(word: str, rng: random.Random) -> str:
    if word in STATE_SYNONYMS and rng.random() < 0.5:
        return _pick(rng, STATE_SYNONYMS[word])
    return word


def _adjectives(words: list[str]) -> list[str]:
    out: list[str] = []
    i = 0
    while i < len(words):
        if words[i] == "not" and i + 1 < len(words):
            out.append(f"not {words[i + 1]}")
            i += 2
        else:
            out.append(words[i])
            i += 1
    return out


def _join(adjs: list[str], rng: random.Random, relative: bool) -> str:
    if len(adjs) < 2:
        return "".join(adjs)
    if relative or rng.random() < 0.3:
        return ", ".join(adjs[:-1]) + " and " + adjs[-1]
    return _pick(rng, (", ", " ")).join(adjs)


def _container(text: str, rng: random.Random) -> str:
    m = re.match(r"^(.*?)\s*\((\w+) (\d)\)$", text)
    if m:  # "large red box (box 1)"
        if rng.random() < 0.4:
            return f"{m.group(2)} {m.group(3)}"
        words = [_state(w, rng) for w in m.group(1).split()]
        return "the " + " ".join(words[:-1] + [_category(words[-1], rng)]) + f" ({m.group(2)} {m.group(3)})"
    words = text.split()
    return "the " + " ".join([_state(w, rng) for w in words[:-1]] + [_category(words[-1], rng)])


def _description(desc: str, rng: random.Random) -> str:
    if desc == "that":
        return _pick(rng, THAT_FORMS)
    m = _DESC_RE.match(desc)
    if not m:
        return " ".join(_category(_state(w, rng), rng) for w in desc.split())
    head = m.group(1).replace(",", " ").split()
    noun, adjs = head[-1], _adjectives(head[:-1])
    adjs = [_state(a, rng) for a in adjs]
    if len(adjs) > 1 and rng.random() < 0.5:
        rng.shuffle(adjs)
    noun = _category(noun, rng)
    pos = ""
    if m.group(2):
        pos = f"{_pick(rng, RELATIONS[m.group(2)])} {_container(m.group(3), rng)}"
    if adjs and rng.random() < 0.35:  # relative clause
        rel = f"{_pick(rng, ('that is', 'which is', 'that' + chr(39) + 's'))} {_join(adjs, rng, True)}"
        if pos and rng.random() < 0.5:
            return f"the {noun} {pos} {rel}"
        return " ".join(x for x in (f"the {noun} {rel}", pos) if x)
    return " ".join(x for x in ("the", _join(adjs, rng, False), noun, pos) if x)


def typo(word: str, rng: random.Random) -> str:
    """One small typo in a word (kind from `TYPO_KINDS`); words under 4 letters are left alone."""
    if len(word) < 4 or not word.isalpha():
        return word
    kind = _pick(rng, TYPO_KINDS)
    i = rng.randrange(1, len(word) - 1)  # keep the first letter, as people mostly do
    if kind == "swap":
        return word[:i] + word[i + 1] + word[i] + word[i + 2:] if word[i] != word[i + 1] else word[:i] + word[i + 1:]
    if kind == "drop":
        return word[:i] + word[i + 1:]
    if kind == "double":
        return word[:i] + word[i] + word[i:]
    near = KEYBOARD_NEIGHBOURS.get(word[i], "")
    return word[:i] + _pick(rng, near) + word[i + 1:] if near else word[:i] + word[i + 1:]


def paraphrase(sentence: str, rng: random.Random | int, *, typo_rate: float = 0.12, max_typos: int = 2) -> str:
    """A paraphrase of a benchmark sentence; same `rng` state (or int seed) → same output."""
    if not isinstance(rng, random.Random):
        rng = random.Random(rng)
    text = sentence.strip().lower().rstrip(".!?").strip()
    m = _OPENING_RE.match(text)
    desc = _description(m.group(1) if m else text, rng)
    if m:
        form = _pick(rng, OPENINGS)
        text = form.format(p=_pick(rng, POLITE), v=_pick(rng, VERBS), d=desc)
    else:
        text = desc
    words = text.split(" ")
    budget = max_typos
    for i, w in enumerate(words):
        if budget and w not in _NO_TYPO and rng.random() < typo_rate:
            t = typo(w, rng)
            if t != w:
                words[i] = t
                budget -= 1
    text = " ".join(words)
    question = text.startswith(("can ", "could ", "would ", "will ", "may "))
    end = "?" if question and rng.random() < 0.7 else "."
    return text[:1].upper() + text[1:] + end
