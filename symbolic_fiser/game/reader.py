"""The robot's reading of the game's texts: what it has seen, as a `World`, the human's actions and the sentence.

`TextReader` reads the benchmark's texts (spec section 9) and nothing else: the opening (`reset`'s ob), every look
(``info['look']``, either view), every inventory (``info['inv']``) and the result of every action (`step`'s ob).
The domain's data (``placement.json``: each type's class, subclass and abilities, and which states it has) fills
in what the texts do not spell out: an object printed ``dusty notebook 0`` is a THING/paper_product with the
notebook's abilities, ``dusty`` true and every other boolean state of a notebook false (the look prints only the
true ones, ``closed`` for open = false and ``toggled-off`` for toggled = false).

Texts are read in any of the forms the benchmark's environment gives them: with or without ``#`` (``notebook 0`` or
``notebook#0``), commas and collapsed whitespace (``ob``), or kept (``info['look']``, the episode files'
``demo_observations_*``). A text that does not follow the grammar is a `TextError` naming the sentence.

What the robot has not seen stays unknown: `seen` holds the places and receptacles whose whole contents a look
listed (a location printed with its contents; at the robot's own location only its open or not-openable
receptacles, as the benchmark prints it; at every other location of the fully observable look every receptacle,
closed ones included). An object known only from the human's action sentences (partially observable) is placed
where those sentences leave it, with the states they imply (``open`` after "Human opens the box 0", false after
"closes") and no others; a location of the room's list that no look has shown has only those too (`unknown_states`
names them).
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from ..actions.human import STATE_EFFECTS, HumanAction
from ..episode import Observation
from ..world import World, make_obj
from .request import Request, RequestError, read_request

ROBOT_AT_HUMAN = "human"
_LOST = ("?", "?")  # an object no text places any more (a seen container stopped listing it)  # the robot's position in front of the human ("move to human")


class TextError(ValueError):
    """A game text the reader cannot read: names the sentence (and the text it came from)."""

    def __init__(self, message: str, sentence: str = "", text: str = ""):
        self.message, self.sentence, self.text = message, sentence, text
        where = f" in {sentence!r}" if sentence else ""
        super().__init__(f"{message}{where}")


def clean(text: str) -> str:
    """A text in one canonical form: ``#`` read as a space, commas dropped, whitespace collapsed (what the
    benchmark's environment does to ``ob``; its looks keep the whitespace)."""
    return " ".join(text.replace("#", " ").replace(",", "").split())


def object_name(type_: str, index: int | str) -> str:
    return f"{type_}#{index}"


# -- the domain's data ----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _TypeData:
    cls: str
    subclass: str
    abilities: tuple[str, ...]
    state_keys: tuple[str, ...]  # the states an object of this type has, in the benchmark's order


class _Vocabulary:
    """What the domain says about names and state words (from ``placement.json``)."""

    def __init__(self, domain):
        from ..generation.placement import load_placement
        from ..logic.domain import default_domain_path
        folder = getattr(domain, "path", domain)
        placement = load_placement(Path(folder) if folder is not None else default_domain_path())
        self.classes = tuple(placement.classes)
        self.human_start = placement.scene.get("human_start", "floor")
        self.state_rules = dict(placement.states)
        self.types: dict[str, _TypeData] = {}
        for name, t in placement.types.items():
            keys = tuple(k for k, rule in placement.states.items() if rule["ability"] in t.abilities)
            self.types[name] = _TypeData(t.cls, t.subclass, tuple(t.abilities), keys)
        # state words: a value word of a valued state (colour, size) or the printed form of a boolean state
        self.value_words: dict[str, str] = {}
        for key, rule in placement.states.items():
            for v in rule.get("choices", ()):
                self.value_words[v] = key
        self.bool_words = {"closed": ("open", False), "toggled-off": ("toggled", False),
                           "toggled-on": ("toggled", True)}
        for key, rule in placement.states.items():
            if "choices" not in rule and key != "toggled":
                self.bool_words[key] = (key, True)
        # a canonical object order: class, subclass and type as the domain lists them, then the index
        self._rank: dict[str, tuple[int, int, int]] = {}
        for ci, cls in enumerate(placement.classes):
            for si, (sub, types) in enumerate(placement.hierarchy.get(cls, {}).items()):
                for ti, t in enumerate(types):
                    self._rank[t] = (ci, si, ti)

    def is_location(self, word: str) -> bool:
        t = self.types.get(word)
        return t is not None and t.cls == "LOCATION"

    def child_relation(self, location: str) -> str:
        t = self.types[location]
        return "inside" if "has-inside" in t.abilities else "ontop"

    def rank(self, name: str) -> tuple:
        type_, _, k = name.partition("#")
        return (*self._rank.get(type_, (99, 99, 99)), int(k) if k.isdigit() else -1, name)

    def states(self, type_: str, words: list[str], sentence: str) -> dict:
        """The states dict of an object of `type_` printed with state `words` (every state of the type gets a
        value: booleans not printed are false, except open and toggled, whose false is printed)."""
        keys = self.types[type_].state_keys
        got: dict = {}
        for w in words:
            if w in self.value_words:
                key, value = self.value_words[w], w
            elif w in self.bool_words:
                key, value = self.bool_words[w]
            else:
                raise TextError(f"unknown state word {w!r}", sentence)
            if key not in keys:
                raise TextError(f"a {type_} has no state {key!r} (word {w!r})", sentence)
            if key in got:
                raise TextError(f"state {key!r} printed twice", sentence)
            got[key] = value
        out: dict = {}
        for key in keys:
            if key in got:
                out[key] = got[key]
            elif "choices" in self.state_rules[key]:
                raise TextError(f"a {type_} is printed with its {key}; none given", sentence)
            elif key in ("open", "toggled"):
                raise TextError(f"a {type_} is printed open or closed / toggled on or off; neither given", sentence)
            else:
                out[key] = False
        return out


# -- the grammar ------------------------------------------------------------------------------------------------
_NAME = r"[a-z][a-z_]*\s\d+"  # an object as the looks and the human's sentences write it: "notebook 0"
_OPENING = re.compile(
    r"^Welcome to the world! In the room there is (?P<room>[^.]*)\. "
    r"(?P<task>(?:The human agent has taken|You cannot see whether).*?Human stops and says '.*?' )?"
    r"Now you are standing on the (?P<start>[a-z_]+)\. (?P<look>.*?) ?"
    r"Now it is your turn to help human to achieve the goal!$")
_TASK = re.compile(r"^(?:Recall your task: )?(?:The human agent has taken a list of actions towards a goal which "
                   r"includes: (?P<acts>.*?) |You cannot see whether the human agent has taken any actions "
                   r"towards the goal\. )Human stops and says '(?P<said>.*)'$")
_HUMAN_ACTS = [(re.compile(p), kind) for p, kind in (
    (r"Human moves to the ([a-z_]+)", "move"),
    (rf"Human picks up the ({_NAME}) from the ({_NAME}) at the ([a-z_]+)", "pick_r"),
    (rf"Human picks up the ({_NAME}) at the ([a-z_]+)", "pick_l"),
    (rf"Human puts the ({_NAME}) (into|on) the ({_NAME}|[a-z_]+)", "put"),
    (rf"Human (opens|closes) the ({_NAME}) at the ([a-z_]+)", "open_r"),
    (r"Human (opens|closes) the ([a-z_]+)", "open_l"),
)]


def _state_patterns() -> list[tuple[re.Pattern, str]]:
    """The human's state changes, read by inverting the benchmark's narration (`actions.human`'s table of its
    wording): each ``{}`` of an action's sentence is one argument (an object ``type k`` or a location), in the
    action's argument order. Longer sentences first, so "cleans up X with T at L" is not read as "X with T"."""
    from ..actions.human import _STATE_NARRATION
    out = []
    for name, template in _STATE_NARRATION.items():
        body = re.escape(template.rstrip(".")).replace(r"\{\}", "{}")
        out.append((re.compile(body.replace("{}", rf"({_NAME}|[a-z_]+)")), name))
    return sorted(out, key=lambda pk: -len(pk[0].pattern))


_HUMAN_STATE_ACTS = _state_patterns()
_HOLDING = "who is currently holding "
_RESULTS = [(re.compile(p + r"$"), kind) for p, kind in (
    (r"You move from the (?P<a>[a-z_]+) to the (?P<b>[a-z_]+)\.", "move"),
    (r"You pick up the (?P<x>.+?) from the (?P<r>.+?) at the (?P<l>[a-z_]+)\.", "pick"),
    (r"You pick up the (?P<x>.+?) from the (?P<l>[a-z_]+)\.", "pick"),
    (r"You put the (?P<x>.+?) (?P<rel>into|on) the (?P<r>.+?) at the (?P<l>[a-z_]+)\.", "put"),
    (r"You put the (?P<x>.+?) (?P<rel>into|on) the (?P<l>[a-z_]+)\.", "put"),
    (r"You give the (?P<x>.+?) to human\.", "give"),
    (r"You take the (?P<x>.+?) from human\.", "take"),
    (r"You (?P<v>open|close) the (?P<x>.+?)\.", "open"),
    (r"You toggle the (?P<x>.+?) (?P<v>on|off)\.", "toggle"),
    (r"You heat the (?P<x>.+?) up with the (?P<l>[a-z_]+)\.", "heat"),
    (r"You cool the (?P<x>.+?) down with the (?P<l>[a-z_]+)\.", "cool"),
    (r"You slice up the (?P<x>.+?) with the (?P<t>.+?)\.", "slice"),
    (r"You make the (?P<x>.+?) soaked in the (?P<l>[a-z_]+)\.", "soak"),
    (r"You clean up the (?P<x>.+?) with the (?P<t>.+?)\.", "clean"),
    (r"(?:I cannot understand\.|I can't understand what you mean!|You are not able to do so\.)", "nothing"),
    (r"You stop the game\.", "nothing"),
    (r"The valid actions you can perform: .*", "nothing"),
)]
GOAL_REACHED = "You reach the goal!"


def name_of(text: str) -> str:
    """An object as the texts write it, as its name: "notebook 0" -> "notebook#0"; a location's name stays as it
    is."""
    t, _, k = text.partition(" ")
    return object_name(t, k) if k else t


@dataclass(frozen=True)
class Answer:
    question: str
    answer: str


class TextReader:
    """What the robot has seen, from the game's texts alone. Feed it the texts in the order the game gives them:
    `read_opening(ob)` after reset (then `read_look(info['look'])`, `read_inventory(info['inv'])` if wanted), and
    after each step `read_result(action, ob)`, `read_look(info['look'])`, `read_inventory(info['inv'])`."""

    def __init__(self, domain=None):
        self.vocab = _Vocabulary(domain)
        self.locations: list[str] = []  # the room's locations (the floor first), in the opening's order
        self._kind: dict[str, tuple[str, str]] = {}  # name -> (type, class) of every object the texts named
        self._states: dict[str, dict] = {}  # name -> states as last printed (absent: never printed)
        self._where: dict[str, tuple[str, str] | None] = {}  # name -> (relation, container); None: held
        self._from_actions: dict[str, tuple[str, str] | None] = {}  # positions the human's sentences imply
        self._human_states: dict[str, dict] = {}  # states as the human's last actions left them (open, toggled...)
        self._seen: set[str] = set()
        self.actions: tuple[HumanAction, ...] | None = None  # None: no task text read yet
        self.sentence: str | None = None
        self.request: Request | None = None  # the sentence's kind, argument and description (None: unread)
        self.destination: str | None = None  # a move_to's said destination, as a name
        self.robot_at: str | None = None
        self.robot_holding: str | None = None
        self.human_holding: list[str] = []
        self.answers: list[Answer] = []
        self.goal_reached = False

    # -- public reading ---------------------------------------------------------------------------------------
    def read_opening(self, ob: str) -> None:
        """The opening text (`reset`'s ob; also the files' first demo observation, which lacks the task part)."""
        text = clean(ob)
        m = _OPENING.match(text)
        if not m:
            raise TextError("not the benchmark's opening text (Welcome ... Now it is your turn ...)", text[:120])
        self._read_room(m.group("room"))
        if m.group("task"):
            self.read_task(m.group("task"))
        self.robot_at = m.group("start")
        self._need_location(self.robot_at, "Now you are standing on the ...")
        self.read_look(m.group("look"))

    def read_task(self, text: str) -> None:
        """The task part: the human's action sentences and "Human stops and says '...'" (the opening's middle,
        the inventory's "Recall your task:", or an episode file's ``task_description``)."""
        t = clean(text)
        m = _TASK.match(t)
        if not m:
            raise TextError("not the task text (the human's actions, then Human stops and says '...')", t[:120])
        acts = m.group("acts")
        self.actions = self._read_actions(acts.split(". ") if acts else [])
        self.sentence = m.group("said")
        try:
            self.request = read_request(self.sentence)
        except RequestError:
            self.request = None
        self.destination = None
        if self.request is not None and self.request.kind.argument == "destination" and self.request.argument is not None:
            self.destination = self._wrapped(self.request.argument, self.sentence)

    def read_inventory(self, inv: str) -> None:
        """``info['inv']`` (or the ob of `inventory`): what the robot holds, then the task."""
        t = clean(inv)
        if t == "unknown":  # the benchmark's info after the game ended
            return
        m = re.match(r"^You are holding (?P<h>.*?)\.(?: (?P<task>Recall your task: .*))?$", t)
        if not m:
            raise TextError("not an inventory text (You are holding ...)", t[:120])
        held = m.group("h")
        if held == "nothing":
            self.robot_holding = None
        else:
            words = held.split()
            if len(words) < 2 or not words[-1].isdigit():
                raise TextError("expected [states] type k", held)
            name = object_name(words[-2], words[-1])
            self._saw_object(name, words[-2], words[:-2], where=None, sentence=held)
            self.robot_holding = name
        if m.group("task") and self.actions is None:
            self.read_task(m.group("task"))

    def read_look(self, look: str) -> None:
        """A look (``info['look']``, or the ob of `look`/`examine`), either view."""
        text = clean(look)
        if text in ("", "unknown"):  # the benchmark's info after the game ended
            return
        sentences = [s.strip() for s in text.split(".") if s.strip()]
        first = sentences[0]
        in_front = "You are in front of the human " + _HOLDING
        if first.startswith("You are at the "):
            here = first[len("You are at the "):]
            self._need_location(here, first)
        elif first.startswith(in_front):
            here = ROBOT_AT_HUMAN
            self._read_human_holding(first[len(in_front):], first)
        else:
            raise TextError("a look starts with 'You are at the L.' or 'You are in front of the human ...'", first)
        self.robot_at = here
        block: str | None = None  # the location whose sentences these are
        listed: dict[str, list[str]] = {}  # container -> the objects the look lists directly in/on it
        printed: set[str] = set()  # containers with a contents sentence
        for s in sentences[1:]:
            m = re.match(r"^You see (?P<w>.*)$", s)
            if m:
                words = m.group("w").split()
                block = words[-1]
                self._need_location(block, s)
                self._states[block] = self.vocab.states(block, words[:-1], s)
                continue
            m = re.match(r"^(?P<p>On|In) (?P<c>[a-z_]+(?: \d+)?) you can see (?P<items>.*)$", s)
            if m:
                c = name_of(m.group("c"))
                relation = "inside" if m.group("p") == "In" else "ontop"
                if block is None:
                    raise TextError("contents before any 'You see L.'", s)
                if c != block and c not in listed.get(block, ()):
                    raise TextError(f"{c} is not listed at the {block}", s)
                if c in printed:
                    raise TextError(f"the contents of {c} are listed twice", s)
                printed.add(c)
                if relation != self._child_relation(c):
                    raise TextError(f"things are not {relation} a {c.partition('#')[0]}", s)
                listed[c] = self._read_items(m.group("items"), relation, c, s)
                if c == block:  # which of its receptacles the look shows the whole contents of
                    for n in listed[c]:
                        if self._kind[n][1] == "RECEPTACLE" and (c != here or self._states[n].get("open", True)):
                            listed.setdefault(n, [])
                continue
            if s.startswith("Human is currently holding "):
                self._read_human_holding(s[len("Human is currently holding "):], s)
                continue
            raise TextError("not a sentence of a look", s)
        self._seen.update(listed)
        shown = {n for names in listed.values() for n in names}
        for where in (self._where, self._from_actions):  # what a seen container no longer shows has left it
            gone = [n for n, w in where.items() if w is not None and w[1] in listed and n not in shown]
            for n in gone:
                del where[n]

    def read_result(self, action: str, ob: str) -> None:
        """The ob of `step(action)`: what the action did (and, for `look`, `inventory` and questions, what it
        showed or the answer)."""
        text = clean(ob)
        if text.endswith(GOAL_REACHED):
            self.goal_reached = True
            text = text[:-len(GOAL_REACHED)].strip()
        act = " ".join(action.split())
        if "question:" in act.lower():  # the benchmark's test for a question
            self.answers.append(Answer(act, text))
            return
        if text.startswith("You are at the ") or text.startswith("You are in front of the human"):
            self.read_look(text)
            return
        if text.startswith("You are holding "):
            self.read_inventory(text)
            return
        for pattern, kind in _RESULTS:
            m = pattern.match(text)
            if m:
                getattr(self, f"_did_{kind}")(m, text)
                return
        raise TextError("not a result text of the benchmark's environment", text)

    def name_in(self, text: str) -> str:
        """The name of an object or place as a text writes it ("large green box (box 2)", "sink"; an answer's
        "box (box#2)")."""
        return self._wrapped(clean(text))

    # -- what was read ----------------------------------------------------------------------------------------
    @property
    def seen(self) -> frozenset[str]:
        """Places and receptacles whose whole contents the robot has seen (a look listed them)."""
        return frozenset(self._seen)

    @property
    def unseen(self) -> frozenset[str]:
        """Known places and receptacles whose contents may hold things the robot does not know of."""
        containers = set(self.locations) | {n for n, (_, c) in self._kind.items() if c == "RECEPTACLE"}
        return frozenset(containers - self._seen)

    @property
    def unknown_states(self) -> frozenset[str]:
        """Objects the robot knows of whose states no look has shown (known from the human's sentences only, or
        locations never looked at): their ``states`` hold at most what the human's sentences say."""
        return frozenset(n for n in self._kind if n not in self._states)

    def observation(self, episode_id: str = "") -> Observation:
        """An `episode.Observation` of what the texts showed: the world (every location of the room's list, every
        object a look, a result or the human's sentences named; the human where its last move took it), the
        human's actions and the sentence."""
        if self.actions is None or self.sentence is None:
            raise TextError("no task read yet (the opening's or the inventory's human actions and sentence)")
        objects = {}
        for n in self._names():
            t, cls = self._kind[n]
            td = self.vocab.types[t]
            where = self._position(n)
            if where is _LOST:
                continue
            rel, container = where if where is not None else (None, None)
            states = self._states.get(n)
            if states is None:  # never printed: only what the human's sentences say (opened, toggled, soaked...)
                states = self._human_states.get(n, {})
            objects[n] = make_obj(n, td.cls, td.subclass, t, td.abilities, rel, container, dict(states))
        moves = [a for a in self.actions if a.verb == "move"]
        human_at = moves[-1].target if moves else (self.actions[0].location if self.actions else None)
        holding = self.human_holding[-1] if self.human_holding else None
        return Observation(episode_id, World(objects, human_at=human_at, human_holding=holding), self.actions,
                           self.sentence)

    # -- helpers ----------------------------------------------------------------------------------------------
    def _names(self) -> list[str]:
        locs = [n for n in self.locations]
        rest = sorted((n for n in self._kind if n not in set(locs)), key=self.vocab.rank)
        return locs + rest

    def _position(self, name: str):
        """(relation, container); None for a location or a held object; _LOST when no text says where it is."""
        if self._kind[name][1] == "LOCATION":
            return None
        if name in self._where:
            return self._where[name]
        return self._from_actions.get(name, _LOST)

    def _child_relation(self, container: str) -> str | None:
        t = self.vocab.types[self._kind[container][0]] if container in self._kind else None
        if t is None:
            return None
        if t.cls == "LOCATION":
            return self.vocab.child_relation(container)
        return "inside" if "has-inside" in t.abilities else "ontop" if "has-ontop" in t.abilities else None

    def _read_room(self, room: str) -> None:
        words = room.split()
        if words[:2] != ["the", "human"]:
            raise TextError("the room's list starts with 'the human'", room)
        locs = []
        rest = words[2:]
        if len(rest) % 2:
            raise TextError("expected 'a L' / 'an L' pairs", room)
        for art, loc in zip(rest[::2], rest[1::2]):
            if art not in ("a", "an") or not self.vocab.is_location(loc):
                raise TextError(f"not a location: {art} {loc}", room)
            locs.append(loc)
        start = self.vocab.human_start if self.vocab.is_location(self.vocab.human_start) else "floor"
        self.locations = [start] + [x for x in locs if x != start]  # the floor is where the robot stands: unlisted
        for loc in self.locations:
            self._kind[loc] = (loc, "LOCATION")

    def _need_location(self, name: str, sentence: str) -> None:
        if not self.vocab.is_location(name):
            raise TextError(f"{name!r} is not a location", sentence)
        if name not in self._kind:
            self._kind[name] = (name, "LOCATION")
            self.locations.append(name)

    def _new_object(self, name: str, type_: str, sentence: str) -> None:
        td = self.vocab.types.get(type_)
        if td is None:
            raise TextError(f"unknown type {type_!r}", sentence)
        if td.cls == "LOCATION":
            raise TextError(f"{name!r} names a location as an object", sentence)
        known = self._kind.get(name)
        if known is None:
            self._kind[name] = (type_, td.cls)

    def _saw_object(self, name: str, type_: str, state_words: list[str], where, sentence: str) -> None:
        self._new_object(name, type_, sentence)
        self._states[name] = self.vocab.states(type_, state_words, sentence)
        self._where[name] = where

    def _read_items(self, items: str, relation: str, container: str, sentence: str) -> list[str]:
        if items == "nothing":
            return []
        names: list[str] = []
        words: list[str] = []
        for w in items.split():
            if w.isdigit():
                if not words:
                    raise TextError("an index without a type", sentence)
                type_ = words[-1]
                name = object_name(type_, w)
                self._saw_object(name, type_, words[:-1], (relation, container), sentence)
                names.append(name)
                words = []
            else:
                words.append(w)
        if words:
            raise TextError(f"words after the last object: {' '.join(words)!r}", sentence)
        return names

    def _read_human_holding(self, text: str, sentence: str) -> None:
        if text == "nothing":
            self.human_holding = []
            return
        parts = [p.strip() for p in re.split(r"(?:^| )the ", text) if p.strip()]
        self.human_holding = [self._wrapped(p, sentence) for p in parts]
        for n in self.human_holding:
            self._where[n] = None

    def _wrapped(self, text: str, sentence: str = "") -> str:
        """An object written the `name_wrap` way ("[size] [color] type (type k)", or the bare type when it is the
        only one of its type; a location by its name) -> its name; unseen objects become known (type only)."""
        m = re.match(r"^(?P<attrs>(?:[a-z_\-]+ )*?)(?P<t>[a-z_]+) \((?P<t2>[a-z_]+) (?P<k>\d+)\)$", text)
        if m:
            if m.group("t") != m.group("t2"):
                raise TextError(f"type and name differ: {text!r}", sentence or text)
            name = object_name(m.group("t"), m.group("k"))
            type_ = m.group("t")
        else:
            words = text.split()
            if not words:
                raise TextError("an empty name", sentence or text)
            type_ = words[-1]
            if self.vocab.is_location(type_) and len(words) == 1:
                self._need_location(type_, sentence or text)
                return type_
            same = [n for n, (t, _) in self._kind.items() if t == type_]
            name = same[0] if len(same) == 1 else object_name(type_, 0)  # a bare type: the only one (index 0)
        self._new_object(name, type_, sentence or text)
        return name

    # -- the human's sentences ----------------------------------------------------------------------------------
    def _read_actions(self, sentences: list[str]) -> tuple[HumanAction, ...]:
        out: list[HumanAction] = []
        at: str | None = None
        where: dict[str, tuple[str, str] | None] = {}
        for raw in sentences:
            s = raw.strip().rstrip(".")
            for pattern, kind in (*_HUMAN_ACTS, *_HUMAN_STATE_ACTS):
                m = pattern.fullmatch(s)
                if m:
                    break
            else:
                raise TextError("not a human action sentence of the benchmark", raw)
            g = m.groups()
            if kind == "move":
                to = self._loc(g[0], raw)
                frm = at if at is not None else (out[-1].location if out else self.vocab.human_start)
                d = {"name": "human-move", "arguments": ["h", frm, to]}
                at = to
            elif kind == "pick_r":
                x, r, loc = self._obj(g[0], raw), self._obj(g[1], raw), self._loc(g[2], raw)
                d = {"name": "human-pick-up-from-receptacle-at-location", "arguments": ["h", x, r, loc]}
                where[r] = (self.vocab.child_relation(loc), loc)
                where[x] = None
                at = loc
            elif kind == "pick_l":
                x, loc = self._obj(g[0], raw), self._loc(g[1], raw)
                d = {"name": "human-pick-up-at-location", "arguments": ["h", x, loc]}
                where[x] = None
                at = loc
            elif kind == "put":
                x, rel = self._obj(g[0], raw), "inside" if g[1] == "into" else "ontop"
                if at is None:
                    raise TextError("the human puts something before any sentence says where it is", raw)
                if " " in g[2]:
                    r = self._obj(g[2], raw)
                    name = f"human-put-{rel}-receptacle-at-location"
                    d = {"name": name, "arguments": ["h", x, r, at]}
                    where[r] = (self.vocab.child_relation(at), at)
                    where[x] = (rel, r)
                else:
                    loc = self._loc(g[2], raw)
                    d = {"name": f"human-put-{rel}-location", "arguments": ["h", x, loc]}
                    where[x] = (rel, loc)
            elif kind == "open_r":
                verb, r, loc = g[0], self._obj(g[1], raw), self._loc(g[2], raw)
                d = {"name": f"human-{'open' if verb == 'opens' else 'close'}-receptacle-at-location",
                     "arguments": ["h", r, loc]}
                where[r] = (self.vocab.child_relation(loc), loc)
                at = loc
                self._human_states.setdefault(r, {})["open"] = verb == "opens"
            elif kind == "open_l":
                verb, loc = g[0], self._loc(g[1], raw)
                d = {"name": f"human-{'open' if verb == 'opens' else 'close'}-location", "arguments": ["h", loc]}
                at = loc
                self._human_states.setdefault(loc, {})["open"] = verb == "opens"
            else:  # a state change: the arguments in the action's order (see `_state_patterns`)
                args = [self._obj(x, raw) if " " in x else self._loc(x, raw) for x in g]
                d = {"name": kind, "arguments": ["h", *args]}
                act = HumanAction.from_dict(d)
                at = act.location
                if act.target != act.location:  # an object acted on where the human stands: directly in/on it
                    where[act.target] = (self.vocab.child_relation(at), at)
                self._human_changed(act)
            out.append(HumanAction.from_dict(d))
        for n, w in where.items():
            self._from_actions[n] = w
        return tuple(out)

    def _human_changed(self, act: HumanAction) -> None:
        """The states a human state change leaves on its target and on the place it stands at (`STATE_EFFECTS`;
        a state other than the action's main one only where the object's type has it)."""
        on_target, on_place = STATE_EFFECTS[act.verb]
        for name, effects in ((act.target, on_target), (act.location, on_place)):
            if name == act.location == act.target and effects is on_place:
                continue
            keys = self.vocab.types[self._kind[name][0]].state_keys
            for i, (key, value) in enumerate(effects):
                if key in keys or (i == 0 and effects is on_target and act.verb != "clean"):
                    self._human_states.setdefault(name, {})[key] = value

    def _loc(self, word: str, sentence: str) -> str:
        self._need_location(word, sentence)
        return word

    def _obj(self, text: str, sentence: str) -> str:
        name = name_of(text)
        self._new_object(name, name.partition("#")[0], sentence)
        return name

    # -- results ------------------------------------------------------------------------------------------------
    def _did_nothing(self, m, text) -> None:
        pass

    def _did_move(self, m, text) -> None:
        b = m.group("b")
        if b == ROBOT_AT_HUMAN:
            self.robot_at = ROBOT_AT_HUMAN
        else:
            self.robot_at = self._loc(b, text)

    def _did_pick(self, m, text) -> None:
        x = self._wrapped(m.group("x"), text)
        self.robot_at = self._loc(m.group("l"), text)
        self.robot_holding = x
        self._where[x] = None

    def _did_put(self, m, text) -> None:
        x = self._wrapped(m.group("x"), text)
        rel = "inside" if m.group("rel") == "into" else "ontop"
        container = self._wrapped(m.group("r"), text) if m.groupdict().get("r") else self._loc(m.group("l"), text)
        self._where[x] = (rel, container)
        if self.robot_holding == x:
            self.robot_holding = None

    def _did_give(self, m, text) -> None:
        x = self._wrapped(m.group("x"), text)
        self._where[x] = None
        if x not in self.human_holding:
            self.human_holding.append(x)
        if self.robot_holding == x:
            self.robot_holding = None

    def _did_take(self, m, text) -> None:
        x = self._wrapped(m.group("x"), text)
        if x in self.human_holding:
            self.human_holding.remove(x)
        self._where[x] = None
        self.robot_holding = x

    def _set_state(self, name: str, key: str, value) -> None:
        st = self._states.get(name)
        if st is not None and key in st:
            st[key] = value

    def _did_open(self, m, text) -> None:
        self._set_state(self._wrapped(m.group("x"), text), "open", m.group("v") == "open")

    def _did_toggle(self, m, text) -> None:
        self._set_state(self._wrapped(m.group("x"), text), "toggled", m.group("v") == "on")

    def _did_heat(self, m, text) -> None:
        x = self._wrapped(m.group("x"), text)
        self._set_state(x, "cooked", True)
        self._set_state(x, "frozen", False)

    def _did_cool(self, m, text) -> None:
        x = self._wrapped(m.group("x"), text)
        self._set_state(x, "cooked", False)
        self._set_state(x, "frozen", True)

    def _did_slice(self, m, text) -> None:
        self._set_state(self._wrapped(m.group("x"), text), "sliced", True)

    def _did_soak(self, m, text) -> None:
        self._set_state(self._wrapped(m.group("x"), text), "soaked", True)

    def _did_clean(self, m, text) -> None:
        x = self._wrapped(m.group("x"), text)
        self._set_state(x, "dusty", False)
        if self._kind[x][1] == "LOCATION":
            self._set_state(x, "stained", False)
