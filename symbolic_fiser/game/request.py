"""What the human asks for, read from the sentence alone: the task's kind, its argument and the object's description.

The benchmark's generator words a request (its ``text_utils.print_utterance``, then ``str.capitalize``) as

* bring_me: ``[please |can you ](hand|bring|give) me D.`` (D: ``that`` or a description ``the ...``);
* move_to: ``[please |can you ]put D over there.`` (the destination unsaid) or ``[please |can you ](move|put) D
  to the T.`` (T: the destination as the texts write it, ``sink``, ``large green box (box 2)``); D is ``it`` or a
  description;
* change_state: ``[please |can you ]V P D.`` or ``... V D P.`` (V a verb of `VERB_PARTICLES`, P its particle: the
  particle comes first when the description is 20 characters or longer).

`read_request` returns a `Request`: the kind (the registry's `Kind`), the argument (the destination's text or
None for move_to, the verb for change_state, None for bring_me) and the description, plus the bring-me sentence
with the same description (`listener_sentence`), which is what the object listener reads (it reads bring-me
requests). A sentence of no such form is a `RequestError`.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from ..kinds import BRING_ME, CHANGE_STATE, MOVE_TO, Kind, kind_of

#: the change-state verbs and the particle the generator adds to each (its ``prep_mapping``)
VERB_PARTICLES = {"toggle": "on", "clean": "up", "cool": "down", "heat": "up", "slice": "up", "soak": "", "open": ""}
_POLITE = re.compile(r"^(?:please |can you )?")


class RequestError(ValueError):
    """A sentence that is no request of the benchmark's forms."""

    def __init__(self, message: str, sentence: str):
        self.sentence = sentence
        super().__init__(f"{message}: {sentence!r}")


@dataclass(frozen=True)
class Request:
    kind: Kind  # the registry's kind (given by name, it is stored as the `Kind`)
    argument: str | None  # move_to: the destination as written (None: "over there"); change_state: the verb
    description: str  # "that" (bring_me) / "it" (the others) or "the ..."

    def __post_init__(self):
        object.__setattr__(self, "kind", kind_of(self.kind))

    @property
    def listener_sentence(self) -> str:
        """The bring-me sentence with this description ("it" reads as "that"): what the object listener hears."""
        d = "that" if self.description in ("it", "that") else self.description
        return f"Bring me {d}."

    @property
    def destination_unsaid(self) -> bool:
        return self.kind.argument == "destination" and self.argument is None


def read_request(sentence: str) -> Request:
    """The `Request` of one sentence (any case; a final period optional)."""
    s = " ".join(sentence.strip().split()).lower()
    if s.endswith("."):
        s = s[:-1]
    s = _POLITE.sub("", s, count=1)
    m = re.fullmatch(r"(?:hand|bring|give) me (?P<d>that|the .+)", s)
    if m:
        return Request(BRING_ME, None, m.group("d"))
    m = re.fullmatch(r"put (?P<d>it|the .+) over there", s)
    if m:
        return Request(MOVE_TO, None, m.group("d"))
    m = re.fullmatch(r"(?:move|put) (?P<d>it|the .+?) to the (?P<t>[^()]+?(?: \([a-z_]+ \d+\))?)", s)
    if m:
        return Request(MOVE_TO, m.group("t"), m.group("d"))
    verb, _, rest = s.partition(" ")
    if verb in VERB_PARTICLES:
        p = VERB_PARTICLES[verb]
        if p and rest.startswith(p + " "):
            rest = rest[len(p) + 1:]
        elif p and rest.endswith(" " + p):
            rest = rest[:-len(p) - 1]
        if rest == "it" or rest.startswith("the "):
            return Request(CHANGE_STATE, verb, rest)
    raise RequestError("not a request of the benchmark's forms (bring me / put ... over there / move ... to "
                       "the ... / a state verb)", sentence)
