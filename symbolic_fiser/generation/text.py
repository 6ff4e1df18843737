"""Texts of a generated episode, in the benchmark's wording: the human's actions (`task_description`) and the
robot's expert demonstration. The sentence itself is `symbolic_fiser.language.surface_text`."""
from __future__ import annotations

from ..actions.human import STATE_EFFECTS, HumanAction
from ..world import World

INTRO = "\nThe human agent has taken a list of actions towards a goal, which includes:\n"
_PUT_PREP = {"inside": "into", "ontop": "on"}


def _n(name: str) -> str:
    return name.replace("#", " ")


def action_line(a: HumanAction) -> str:
    """One line of the benchmark's task description (object names as ``type k``)."""
    if a.verb in STATE_EFFECTS:  # toggle, heat, cool, slice, soak, clean: the action's own narration
        return a.narration()
    if a.verb == "move":
        return f"Human moves to the {a.target}."
    if a.verb in ("open", "close"):
        verb = "opens" if a.verb == "open" else "closes"
        if a.target == a.location:
            return f"Human {verb} the {_n(a.target)}."
        return f"Human {verb} the {_n(a.target)} at the {a.location}."
    if a.verb == "pick":
        if a.container == a.location:
            return f"Human picks up the {_n(a.target)} at the {a.location}."
        return f"Human picks up the {_n(a.target)} from the {_n(a.container)} at the {a.location}."
    return f"Human puts the {_n(a.target)} {_PUT_PREP[a.relation]} the {_n(a.container)}."


def task_description(actions, sentence: str) -> str:
    lines = "".join(action_line(a) + "\n" for a in actions)
    return f"{INTRO}{lines}Human stops and says, '{sentence}'\n"


def expert_demo(world: World, target: str) -> list[str]:
    """The benchmark's expert for a bring-me task: go to the target's location, open what is closed on the way,
    pick it up, go to the human, give it. Names as the robot's environment writes them."""
    obj = world[target]
    pos = world[obj.container]
    name = world.display_name
    out: list[str] = []
    if pos.is_location:
        out.append(f"move to {pos.name}")
        if pos.openable and not pos.is_open:
            out.append(f"open {pos.name}")
        out.append(f"pick up {name(target)}")
    else:
        loc = world[pos.container]
        out.append(f"move to {loc.name}")
        if loc.openable and not loc.is_open:
            out.append(f"open {loc.name}")
        if pos.openable and not pos.is_open:
            out.append(f"open {name(pos.name)}")
        out.append(f"pick up {name(target)} from {name(pos.name)}")
    out += ["move to human", f"give {name(target)} to human"]
    return out


# -- the sentence and the expert of move_to and change_state (text_interface/text_utils.py print_utterance,
#    expert_demonstration.py) ---------------------------------------------------------------------------------
MOVE_VERBS = ("move ", "put ")
LONG_OBJECT = 20  # a change_state object text this long or longer puts the particle right after the verb


def _pick(rng, options):
    return options[int(rng.integers(len(options)))]


def kind_sentence(kind: str, utterance, said_argument, world: World, rng, particles: dict) -> str:
    """The sentence of a move_to or change_state utterance. `particles`: verb -> particle (" up", "", ...)."""
    from ..language.surface import POLITENESS, container_text, description_text
    obj = "it" if utterance.is_that else description_text(utterance, world)
    prefix = _pick(rng, POLITENESS)
    if kind == "move_to":
        if said_argument is None:
            text = f"{prefix}put {obj} over there."
        else:
            text = f"{prefix}{_pick(rng, MOVE_VERBS)}{obj} to the {container_text(world, said_argument)}."
    elif kind == "change_state":
        verb, particle = said_argument, particles[said_argument]
        if len(obj) >= LONG_OBJECT:
            text = f"{prefix}{verb}{particle} {obj}."
        else:
            text = f"{prefix}{verb} {obj}{particle}."
    else:
        raise ValueError(f"kind_sentence: {kind!r} (bring_me: language.surface_text)")
    return text.capitalize()


class _Expert:
    """The benchmark's expert steps, tracking what it has opened so that nothing is opened twice."""

    def __init__(self, world: World):
        self.world = world
        self.opened: set[str] = set()
        self.out: list[str] = []

    def _open(self, name: str, label: str):
        o = self.world[name]
        if o.openable and not o.is_open and name not in self.opened:
            self.out.append(f"open {label}")
            self.opened.add(name)

    def fetch(self, target: str):
        """find_and_pick_up_obj: go where `target` rests, open what is closed, pick it up."""
        w, name = self.world, self.world.display_name
        pos = w[w[target].container]
        if pos.is_location:
            self.out.append(f"move to {pos.name}")
            self._open(pos.name, pos.name)
            self.out.append(f"pick up {name(target)}")
        else:
            loc = w[pos.container]
            self.out.append(f"move to {loc.name}")
            self._open(loc.name, loc.name)
            self._open(pos.name, name(pos.name))
            self.out.append(f"pick up {name(target)} from {name(pos.name)}")

    def place(self, target: str, dest: str):
        """move_to_pos: go to the destination's location, open it (and the destination), put the target in/on."""
        w, name = self.world, self.world.display_name
        d = w[dest]
        prep = "into" if d.child_relation == "inside" else "onto"
        if d.is_location:
            self.out.append(f"move to {dest}")
            self._open(dest, dest)
            self.out.append(f"put {name(target)} {prep} {dest}")
        else:
            loc = d.container
            self.out.append(f"move to {loc}")
            self._open(loc, loc)
            self._open(dest, name(dest))
            self.out.append(f"put {name(target)} {prep} {name(dest)}")


def expert_demo_move(world: World, target: str, dest: str) -> list[str]:
    """The benchmark's expert for move_to: fetch the target, take it to the destination, put it in or on."""
    e = _Expert(world)
    e.fetch(target)
    e.place(target, dest)
    return e.out
