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


# -- the sentence of move_to and change_state (text_interface/text_utils.py print_utterance); their expert is
#    planning.expert's recipe (generation.general.kind_expert) ----------------------------------------------------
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
