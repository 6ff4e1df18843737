"""Sentence → `Reading` / `Utterance`: a lark grammar of the benchmark's surface language, plus scene checks.

`parse_task` reads a request of any kind (spec section 10: bring_me, move_to, change_state) into a
`task.Reading` (kind, description, argument); `parse_sentence` reads a bring-me request into its description
(a request of another kind is a `SentenceError` there: its argument would be lost).

``parse_sentence("Please give me the dusty one in the large red box (box 1).", world)`` gives
``Utterance(states=(("dusty", True),), relation="inside", container="box#1")``. The opening words (politeness,
verb) are read and dropped: the benchmark re-draws them, they carry nothing. A sentence that cannot be read
raises `SentenceError` naming the column and what was expected there; nothing else is ever raised for a string.

With a `world` (or a `Taxonomy`) the category word is checked and resolved to its level (class / subclass /
type; a word naming both a subclass and a type, like "box", gets the subclass, the cheaper word for the
benchmark's speaker, and keeps the other in ``other_levels``). With a world the container is checked too: it
must exist, hold things the way the preposition says, and have the size and colour the sentence gives it; a
receptacle named without its id ("the small tray") must be the only one of its type that fits.
"""
from __future__ import annotations

from functools import lru_cache
from importlib import resources

from lark import Lark, Token, Tree
from lark.exceptions import LarkError, UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from ..world import World
from ..kinds import kind_of
from .task import Reading, task_domain
from .utterance import CLEAN, Taxonomy, Utterance, UtteranceError

#: the benchmark's state words as written → (state key, value)
STATE_WORDS = {
    "dusty": ("dusty", True), "stained": ("stained", True), "clean": (CLEAN, True),
    "open": ("open", True), "closed": ("open", False),
    "cooked": ("cooked", True), "uncooked": ("cooked", False),
    "frozen": ("frozen", True), "unfrozen": ("frozen", False),
    "sliced": ("sliced", True), "unsliced": ("sliced", False),
    "soaked": ("soaked", True), "not soaked": ("soaked", False),
    # the benchmark writes toggled=True as "toggled-off" and toggled=False as "toggled-on" (sic)
    "toggled-off": ("toggled", True), "toggled-on": ("toggled", False),
}
#: the same, keyed by the grammar's rule names (sentence.lark)
_STATE_RULES = {w.replace("-", "_").replace(" ", "_"): v for w, v in STATE_WORDS.items()}
_READABLE = {"WORD": "a category word", "INT": "a number", "$END": "end of sentence", "COMMA": '","',
             "FINAL_ON": '"on" (the last word)',
             "PERIOD": '"."', "LPAR": '"("', "RPAR": '")"', "HASH": '"#"'}


class SentenceError(ValueError):
    """A sentence that cannot be read: the text, the column (0-based) and what was expected there."""

    def __init__(self, text: str, position: int | None, message: str, expected: tuple[str, ...] = ()):
        self.text = text
        self.position = position
        self.message = message
        self.expected = expected
        where = f" at column {position + 1}" if position is not None else ""
        exp = f"; expected {', '.join(expected)}" if expected else ""
        caret = f"\n  {text}\n  {' ' * position}^" if position is not None and len(text) < 200 else ""
        super().__init__(f"cannot read sentence {text!r}{where}: {message}{exp}{caret}")


@lru_cache(maxsize=1)
def _lark() -> Lark:
    grammar = resources.files(__package__).joinpath("sentence.lark").read_text(encoding="utf-8")
    return Lark(grammar, parser="lalr", start="start")


def _expected(e: UnexpectedInput, fallback) -> tuple[str, ...]:
    """What the parser would have accepted (the lexer's own list folds keywords into WORD)."""
    names = set(fallback or ())
    ip = getattr(e, "interactive_parser", None)
    if ip is not None:
        try:
            names = set(ip.accepts())
        except Exception:  # noqa: BLE001 - only for a better message; keep the lexer's list
            pass
    return _readable(names)


def _readable(names) -> tuple[str, ...]:
    lark = _lark()
    out = set()
    for name in names:
        if name in _READABLE:
            out.add(_READABLE[name])
            continue
        try:
            term = lark.get_terminal(name)
        except (KeyError, AttributeError):
            out.add(name.lower())
            continue
        if term.pattern.type == "str":
            out.add(f'"{term.pattern.value}"')
        else:
            out.add(name.lower())
    return tuple(sorted(out))


def parse_sentence(text: str, world: World | None = None, taxonomy: Taxonomy | None = None) -> Utterance:
    """Read a bring-me sentence into its description. Raises `SentenceError` (column, expected) if it cannot be
    read, or if it is a request of another kind (`parse_task` reads those)."""
    reading = parse_task(text, world, taxonomy)
    if reading.kind.argument != "none":
        raise SentenceError(text, None, f"a {reading.kind} request, not a bring-me one (parse_task reads it)")
    return reading.description


def parse_task(text: str, world: World | None = None, taxonomy: Taxonomy | None = None) -> Reading:
    """Read a request of any kind: (kind, description, argument). Raises `SentenceError` if it cannot be read.
    With a world the destination of a move_to is checked as a container is (it must exist and hold things);
    without one it is the name as written (``box#1``, or the bare type: `resolve_reading` resolves it)."""
    if not isinstance(text, str):
        raise TypeError(f"a sentence is a string, got {type(text).__name__}")
    if taxonomy is None and world is not None:
        taxonomy = Taxonomy.from_world(world)
    tree = _tree(text)
    try:
        return _build_task(tree.children[0], text, world, taxonomy)
    except UtteranceError as e:
        raise SentenceError(text, None, str(e)) from None


def _tree(text: str) -> Tree:
    low = text.lower()
    try:
        return _lark().parse(low)
    except UnexpectedCharacters as e:
        raise SentenceError(text, e.pos_in_stream, f"unexpected character {low[e.pos_in_stream]!r}",
                            _expected(e, e.allowed)) from None
    except UnexpectedEOF as e:
        raise SentenceError(text, len(text), "the sentence stops too early", _expected(e, e.expected)) from None
    except UnexpectedToken as e:
        if e.token.type == "$END":
            raise SentenceError(text, len(text), "the sentence stops too early", _expected(e, e.expected)) from None
        pos = e.token.start_pos if e.token.start_pos is not None else len(text)
        raise SentenceError(text, pos, f"unexpected {str(e.token)!r}", _expected(e, e.expected)) from None
    except UnexpectedInput as e:  # any other lark input error
        raise SentenceError(text, getattr(e, "pos_in_stream", None), str(e).splitlines()[0]) from None
    except LarkError as e:
        raise SentenceError(text, None, str(e).splitlines()[0]) from None


#: the grammar's request rules (sentence.lark) -> the task kind they read
_RULE_KIND = {"bring": "bring_me", "move_unsaid": "move_to", "move_said": "move_to", "change": "change_state"}


def _build_task(request: Tree, text: str, world: World | None, taxonomy: Taxonomy | None) -> Reading:
    tasks = task_domain()
    kind = kind_of(_RULE_KIND[request.data])
    description = next(t for t in request.iter_subtrees_topdown() if t.data in ("that", "the", "it"))
    argument = None
    for part in request.children:
        if not isinstance(part, Tree):
            continue
        if part.data == "destination":
            argument = _container_name(part.children[0], text, world, None)
        elif part.data == "change_body" or part.data in tasks.verbs:
            argument = part.data  # the grammar names each verb's rule by the verb (sentence.lark)
    return Reading(kind, _build(description, text, world, taxonomy), argument)


def _start(tok: Token) -> int | None:
    return tok.start_pos


@lru_cache(maxsize=1)
def _reserved() -> frozenset[str]:
    """The grammar's keywords: never a category or container word (the contextual lexer would let "the the"
    through as a category word "the")."""
    return frozenset(t.pattern.value for t in _lark().terminals if t.pattern.type == "str")


def _check_word(word: str, text: str, tok: Token, what: str) -> None:
    if word in _reserved():
        raise SentenceError(text, _start(tok), f"{word!r} cannot be {what}")


def _build(description: Tree, text: str, world: World | None, taxonomy: Taxonomy | None) -> Utterance:
    if description.data in ("that", "it"):
        return Utterance()
    states: dict[str, bool | str] = {}
    category = level = None
    other_levels: tuple[str, ...] = ()
    relation = container = None
    for part in description.children:
        if not isinstance(part, Tree):
            continue
        if part.data == "states":
            for st in part.children:
                if not isinstance(st, Tree):
                    continue
                if st.data == "state":  # colour / size: a sub-rule
                    st = st.children[0]
                tok = st.children[0]
                if st.data in ("color", "size"):
                    key, value = st.data, str(tok)
                else:
                    key, value = _STATE_RULES[st.data]
                if key in states:
                    clash = "given twice" if states[key] == value else "contradicts an earlier state word"
                    raise SentenceError(text, _start(tok), f"state word {str(tok)!r} {clash}")
                states[key] = value
        elif part.data == "one":
            pass
        elif part.data == "category":
            tok = part.children[0]
            _check_word(str(tok), text, tok, "a category word")
            category, level, other_levels = _category(str(tok), text, _start(tok), taxonomy)
        elif part.data == "position":
            relation, container = _position(part, text, world)
    if CLEAN in states and "dusty" in states and "stained" in states:
        raise SentenceError(text, None, "'clean' contradicts both 'dusty' and 'stained'")
    return Utterance(category, level, relation, container, tuple(states.items()), other_levels)


def _category(word: str, text: str, pos: int | None, taxonomy: Taxonomy | None):
    if taxonomy is None:
        levels = Taxonomy({}, {}).levels(word)  # class words are known without a scene
        if levels:
            return levels[0][1], "class", ()
        if "-" in word:
            raise SentenceError(text, pos, f"{word!r} is not a category word")
        return word, None, ()  # resolved later against a world
    levels = taxonomy.levels(word)
    if not levels:
        raise SentenceError(text, pos, f"unknown category word {word!r}: not a class, subclass or type of "
                            "any object in the scene")
    if len({name for _, name in levels}) > 1:  # a class word that is also a subclass/type name: keep the class
        levels = levels[:1]
    return levels[0][1], levels[0][0], tuple(lv for lv, _ in levels[1:])


def _position(part: Tree, text: str, world: World | None) -> tuple[str, str]:
    prep = part.children[0]
    relation = "inside" if prep.type == "IN" else "ontop"
    cont = next(c for c in part.children if isinstance(c, Tree) and c.data == "container")
    return relation, _container_name(cont, text, world, relation)


def _container_name(cont: Tree, text: str, world: World | None, relation: str | None) -> str:
    """The object a container phrase names (checked against `world` if given: it must exist, have the size
    and colour said and hold things, by `relation` if that is not None)."""
    size = color = None
    word_tok = None
    label = None
    for c in cont.children:
        if isinstance(c, Tree) and c.data == "size":
            size = str(c.children[0])
        elif isinstance(c, Tree) and c.data == "color":
            color = str(c.children[0])
        elif isinstance(c, Tree) and c.data == "label":
            label = c
        elif isinstance(c, Token) and c.type == "WORD":
            word_tok = c
    ctype = str(word_tok)
    _check_word(ctype, text, word_tok, "a container")
    name = ctype
    if label is not None:
        ltype = next(t for t in label.children if isinstance(t, Token) and t.type == "WORD")
        lnum = next(t for t in label.children if isinstance(t, Token) and t.type == "INT")
        _check_word(str(ltype), text, ltype, "a container")
        if str(ltype) != ctype:
            raise SentenceError(text, _start(ltype), f"the id ({ltype} {lnum}) does not name a {ctype}")
        name = f"{ctype}#{int(str(lnum))}"
    if world is None:
        return name
    return _resolve_container(world, text, word_tok, ctype, name, label is not None, relation, size, color)


def _resolve_container(world: World, text: str, tok: Token, ctype: str, name: str, has_label: bool,
                       relation: str | None, size: str | None, color: str | None) -> str:
    pos = _start(tok)
    if has_label or name in world:
        if name not in world:
            raise SentenceError(text, pos, f"no container {name!r} in the scene")
        candidates = [name]
    else:
        candidates = [n for n in world.of_type(ctype)
                      if (size is None or world[n].states.get("size") == size)
                      and (color is None or world[n].states.get("color") == color)]
        if not candidates:
            raise SentenceError(text, pos, f"no {' '.join(w for w in (size, color, ctype) if w)} in the scene")
        if len(candidates) > 1:
            raise SentenceError(text, pos, f"{ctype!r} names {len(candidates)} objects; an id like "
                                f"'({ctype} 0)' is needed")
    obj = world[candidates[0]]
    for key, want in (("size", size), ("color", color)):
        if want is not None and obj.states.get(key) != want:
            raise SentenceError(text, pos, f"{obj.name} is not {want}")
    holds = obj.child_relation
    if holds is None:
        raise SentenceError(text, pos, f"{obj.name} is not a container")
    if relation is not None and holds != relation:
        have, said = ("in" if holds == "inside" else "on"), ("in" if relation == "inside" else "on")
        raise SentenceError(text, pos, f"things are {have} the {ctype}, not {said} it")
    return obj.name


def resolve(utterance: Utterance, world: World) -> Utterance:
    """Resolve what a world-less parse left open (category level, a container named by its bare type)."""
    category, level, other = utterance.category, utterance.level, utterance.other_levels
    if category is not None and level is None:
        levels = Taxonomy.from_world(world).levels(category)
        if not levels:
            raise SentenceError(str(utterance), None, f"unknown category word {category!r}")
        category, level, other = levels[0][1], levels[0][0], tuple(lv for lv, _ in levels[1:])
    container = utterance.container
    if container is not None and container not in world:
        found = world.of_type(container)
        if len(found) != 1:
            raise SentenceError(str(utterance), None, f"container {container!r} does not name one object")
        container = found[0]
    return Utterance(category, level, utterance.relation, container, utterance.states, other)


def resolve_reading(reading: Reading, world: World) -> Reading:
    """`resolve` of the description, and a move_to destination named by its bare type resolved in `world`."""
    argument = reading.argument
    if reading.kind.argument == "destination" and argument is not None and argument not in world:
        found = world.of_type(argument)
        if len(found) != 1:
            raise SentenceError(str(reading), None, f"destination {argument!r} does not name one object")
        argument = found[0]
    return Reading(reading.kind, resolve(reading.description, world), argument)
