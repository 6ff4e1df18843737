"""Baselines for the game (issue #19), as step-wise agents (`game.play` protocol): they read only the game's texts
(the opening, ``info['look']``, ``info['inv']``, each action's result) through `game.reader.TextReader`; never
``info['valid']``, which lists "open R" only for closed receptacles with something inside.

* `sweep`: the benchmark's heuristic made to explore. It walks the room's locations in the opening's order (the
  floor, where it starts, first), opens the location if it is closed and then every closed receptacle there, and
  as soon as it knows a thing the sentence fits (A(u), read by the project's parser on what it has seen) of a type
  the human picked up or put, that the human has not touched and that it has not handed over yet, it fetches it
  ("pick up", "move to human", "give"). A wrong hand-over leaves the thing with the human; the sweep goes on
  from where it was. When every place is swept it hands over, in that order, things the sentence fits of any
  type, then things of the human's types; then it stops.
* `random-game`: uniform over the actions it can form from what it has seen: a move to each listed location or to
  the human, "open" of each closed thing where it stands, "pick up" of each thing it sees where it stands (hands
  empty), "give" of what it holds in front of the human. Seeded by the opening text (the same game, the same
  moves). The benchmark's random agent draws from ``info['valid']``; this one cannot read it.
"""
from __future__ import annotations

import random
import zlib

from ..game.reader import name_of
from .registry import register


def _say(name: str) -> str:
    """An object's name as the game reads it in an action: ``type k``."""
    t, sep, k = name.partition("#")
    return f"{t} {k}" if sep else name


class _TextAgent:
    """Shared body: the reader, fed every text `play` passes on."""

    privileged = False
    stepwise = True  # a game agent: begin / next_action / observe (no one-shot `act`)

    def __init__(self, domain=None, seed: int = 0):
        self.domain = domain
        self.seed = seed
        self.reader = None

    def begin(self, opening: str, look: str, inv: str) -> None:
        from ..game.reader import TextReader
        self.reader = TextReader(self.domain)
        self.robot_opened: set[str] = set()
        self.reader.read_opening(opening)
        if look:
            self.reader.read_look(look)
        if inv:
            self.reader.read_inventory(inv)
        self._start(opening)

    def _start(self, opening: str) -> None:
        pass

    def observe(self, action: str, ob: str, reward: float, done: bool, look: str, inv: str) -> None:
        r = self.reader
        if action.split()[:1] == ["open"] and ob.startswith("You open the "):
            self.robot_opened.add(name_of(" ".join(action.split()[1:])))
        r.read_result(action, ob)
        if look and not done:
            r.read_look(look)
        if inv and not done:
            r.read_inventory(inv)
        self._after(action, ob, done)

    def _after(self, action: str, ob: str, done: bool) -> None:
        pass

    # -- what the robot knows -------------------------------------------------------------------------------
    def world(self):
        return self.reader.observation().world

    def spoken_world(self, world=None):
        """The seen world (or `world`) as the human left it when speaking: what the robot opened itself shown
        closed again (the sentence describes states before the robot acted: "the closed one in the cabinet")."""
        w = self.world() if world is None else world
        changed = [w[n].with_state("open", False) for n in self.robot_opened if n in w]
        return w.with_objects(changed) if changed else w

    def here(self) -> str | None:
        return self.reader.robot_at

    def holding(self) -> str | None:
        return self.reader.robot_holding

    @staticmethod
    def pick_action(world, name: str) -> str:
        obj = world[name]
        c = obj.container
        if c is not None and c in world and not world[c].is_location:
            return f"pick up {_say(name)} from {_say(c)}"
        return f"pick up {_say(name)}"

    def visible_here(self, world) -> list[str]:
        """Things the robot sees where it stands: on/in the location (if seen) and in its seen receptacles."""
        at = self.here()
        seen = self.reader.seen
        if at is None or at == "human" or at not in seen:
            return []
        out = []
        for n in world.contents(at):
            out.append(n)
            if n in seen:
                out.extend(world.contents(n))
        return out


@register("sweep", description="game baseline (step-wise): visit every location in order, open what is closed, "
          "hand over the first seen thing the sentence fits of a type the human handled")
class SweepAgent(_TextAgent):
    name = "sweep"

    def _start(self, opening: str) -> None:
        self.queue: list[tuple[str, dict | None]] = []
        self.handed: set[str] = set()  # given to the human (a wrong one stays with the human)
        self.tried_open: set[str] = set()
        self.visited: set[str] = {self.here()}
        self.first_seen: dict[str, int] = {}
        self._note_seen()
        obs = self.reader.observation()
        self.touched = {a.target for a in obs.actions if a.verb in ("pick", "put")}
        self.types = {n.partition("#")[0] for n in self.touched}

    def _note_seen(self) -> None:
        for n in self.world().objects:
            self.first_seen.setdefault(n, len(self.first_seen))

    def _after(self, action: str, ob: str, done: bool) -> None:
        if not done:
            self._note_seen()

    def fits(self, world) -> set[str]:
        """A(u): the things the sentence fits, read (grammar, then the lenient reader) on the seen world."""
        from ..language import literal_objects
        from ..language.listener import read_sentence
        utterance, _, _ = read_sentence(self.reader.sentence, world)
        return set(literal_objects(utterance, world))

    def _reachable(self, world, name: str) -> bool:
        """It rests at a known location, in a container whose contents the robot saw (so it can pick it up)."""
        obj = world[name]
        return obj.container is not None and world.location_of(name) is not None and obj.container in self.reader.seen

    def _candidate(self, world, stage: int) -> str | None:
        fits = self.fits(self.spoken_world())
        pool = [n for n in world.movables if n not in self.touched and n not in self.handed
                and self._reachable(world, n)]
        if stage == 0:
            pool = [n for n in pool if n in fits and world[n].type in self.types]
        elif stage == 1:
            pool = [n for n in pool if n in fits]
        else:
            pool = [n for n in pool if world[n].type in self.types]
        pool.sort(key=lambda n: (self.first_seen.get(n, 10**9), n))
        return pool[0] if pool else None

    def _fetch(self, world, name: str, why: dict) -> None:
        loc = world.location_of(name)
        steps = ([f"move to {loc}"] if self.here() != loc else []) + [
            self.pick_action(world, name), "move to human", f"give {_say(name)} to human"]
        self.queue = [(steps[0], why)] + [(a, None) for a in steps[1:]]
        self.handed.add(name)

    def _to_open(self, world, loc: str) -> str | None:
        """The next closed thing at `loc` the sweep has not tried to open: the location, then its receptacles."""
        o = world[loc]
        if o.openable and not o.is_open and loc not in self.tried_open:
            return loc
        if loc in self.reader.seen:
            for n in world.contents(loc):
                r = world[n]
                if r.is_receptacle and r.openable and not r.is_open and n not in self.tried_open:
                    return n
        return None

    def _explore(self, world) -> str | None:
        """Where it stands first, then the locations in the opening's order: go to the first one not visited or
        with a closed thing not yet opened, and open what is closed there."""
        at = self.here()
        for loc in [at] + list(self.reader.locations):
            if loc not in world or not world[loc].is_location:
                continue
            if loc not in self.visited:
                self.visited.add(loc)
                return f"move to {loc}"
            thing = self._to_open(world, loc)
            if thing is None:
                continue
            if loc != at:
                return f"move to {loc}"
            self.tried_open.add(thing)
            return f"open {_say(thing)}"
        return None

    def next_action(self):
        from ..game.play import Move
        if self.queue:
            action, why = self.queue.pop(0)
            return Move(action, why)
        world = self.world()
        held = self.holding()
        if held is not None and held not in self.handed:  # holding something a refused step left: hand it over
            self.handed.add(held)
            return Move("move to human" if self.here() != "human" else f"give {_say(held)} to human")
        target = self._candidate(world, 0)
        if target is not None:
            self._fetch(world, target, {"target": target, "rule": "fits the sentence, a type the human handled"})
            return self.next_action()
        step = self._explore(world)
        if step is not None:
            return Move(step)
        for stage, rule in ((1, "swept: fits the sentence"), (2, "swept: a type the human handled")):
            target = self._candidate(world, stage)
            if target is not None:
                self._fetch(world, target, {"target": target, "rule": rule})
                return self.next_action()
        return Move("stop", {"rule": "swept, nothing left to hand over"})


@register("random-game", description="game baseline (step-wise): uniform over the actions it can form from what "
          "it has seen (moves, open, pick up, give); never reads info['valid']")
class RandomGameAgent(_TextAgent):
    name = "random-game"

    def _start(self, opening: str) -> None:
        self.rng = random.Random(zlib.crc32(f"{self.seed}:{opening}".encode()))

    def candidates(self) -> list[str]:
        world = self.world()
        at, held = self.here(), self.holding()
        out = [f"move to {loc}" for loc in self.reader.locations if loc != at]
        if at != "human":
            out.append("move to human")
        if at == "human":
            if held is not None:
                out.append(f"give {_say(held)} to human")
            return out
        if at in world:
            loc = world[at]
            if loc.openable and not loc.is_open:
                out.append(f"open {at}")
            for n in self.visible_here(world):
                o = world[n]
                if o.openable and not o.is_open:
                    out.append(f"open {_say(n)}")
                if held is None:
                    out.append(self.pick_action(world, n))
        return out

    def next_action(self):
        from ..game.play import Move
        options = self.candidates()
        return Move(self.rng.choice(options), {"options": len(options)})
