"""`fiser-explore`: the partially observable game played over the scene belief (issue #19, items 2-3).

At each step the robot knows what the texts showed (`game.reader.TextReader`). From that it builds the scene belief
(`belief.SceneBelief`) and hears the sentence over it (`belief.listen_over_belief`: `fiser`'s plan recognition and
listener on worlds drawn from the belief, weighted by how well each explains the human's actions), with every
object it handed over without ending the game ruled out. That gives P(handing over x ends the game) for each known
x, and P(a meant object it has not seen lies in/on container c) for each place and receptacle.

The rule (docs/game.md, "Where to look", fixed before its figure): each option is a place to search, with p its
probability of holding a meant object and c the steps it costs to find out and finish there; take the option with
the largest p / c (the index rule of optimal search, which minimises the expected steps to success when each
search settles its place), and stop when every option has 100 p < c (it cannot pay for its steps) or needs more
steps than the game has left (the step limit is the game's, `step_limit`). The options:

* hand over a known thing x it can reach: p = P(x), c = the steps to fetch and give it (move there unless there,
  pick up, move to the human, give);
* open a closed place or receptacle where it stands: p = P(a meant unseen thing is in it), c = 1 + 3 (the open,
  then pick up, move, give);
* go to another location: p = P(a meant unseen thing rests there), c = 1 (the move) + 1 if it is closed + 3.

When the belief is a point mass (every place seen and opened) the hand-over is `fiser`'s own decision on that world
(the fully observable one); after a wrong hand-over the rule goes on with what is left.
"""
from __future__ import annotations

import numpy as np

from ..ranking import order
from ..game.reader import name_of
from .game_baselines import _TextAgent, _say
from .registry import register

FETCH = 3  # pick up, move to the human, give


@register("fiser-explore", description="game agent (step-wise, partially observable): fiser's listener over the "
          "scene belief; searches by P(meant here) / steps (hand over, open, or go look)")
class FiserExploreAgent(_TextAgent):
    name = "fiser-explore"
    finish = FETCH  # the steps to finish once a meant thing is found (pick up, move to the human, give)
    listener_name = "fiser-relaxed-tables"  # the listener it hears the sentence with (a registered agent; the
    # game's, `ask.AskingAgent.listener_class`: on v2's templates the same as fiser's)

    def __init__(self, domain=None, seed: int = 0, n_worlds: int = 4, step_limit: int = 40, weigh: str = "actions",
                 goal_space: str | None = None):
        super().__init__(domain, seed)
        self.goal_space = goal_space  # the listener's goal space (`agents.registry.get`)
        self.n_worlds = n_worlds
        self.step_limit = step_limit
        self.weigh = weigh
        self._fiser = None
        self._model = None

    @property
    def fiser(self):
        if self._fiser is None:
            from .registry import get
            self._fiser = get(self.listener_name, goal_space=self.goal_space)
        return self._fiser

    def _start(self, opening: str) -> None:
        from ..belief import SceneModel
        self._model = self._model or SceneModel.load()
        self.queue: list[tuple[str, dict | None]] = []
        self.handed: list[str] = []
        self.picked_from: dict[str, tuple[str | None, str | None]] = {}
        self.steps = 0
        self._key = None
        self._listening = None
        self.rng = np.random.default_rng(self.seed)

    def observe(self, action: str, ob: str, reward: float, done: bool, look: str, inv: str) -> None:
        world = self.world()
        if action.startswith("pick up ") and ob.startswith("You pick up the "):
            name = name_of(action[len("pick up "):].split(" from ")[0])
            if name in world and name not in self.picked_from:
                self.picked_from[name] = (world[name].relation, world[name].container)
        super().observe(action, ob, reward, done, look, inv)
        self.steps += 1

    # -- the belief and the listener ----------------------------------------------------------------------------
    def as_spoken(self, world):
        """The world as the human left it: the robot's own opens undone, what it picked up back in place."""
        w = self.spoken_world(world)
        back = [w[n].placed(*where) for n, where in self.picked_from.items() if n in w and where[1] in w]
        if back:
            w = w.with_objects(back)
            if w.human_holding in self.picked_from:
                w = w.with_human(holding=None)
        return w

    def heard_observation(self):
        """What the listener hears: the reader's observation (a task of another kind hears its description)."""
        return self.reader.observation()

    def listening(self):
        from ..belief import SceneBelief, listen_over_belief
        obs = self.heard_observation()
        key = (tuple(sorted(obs.world.objects)), self.reader.seen, tuple(self.handed),
               tuple(sorted(self.robot_opened)))
        if key != self._key:
            belief = SceneBelief.from_view(obs.world, self.reader.seen, obs.actions, self._model,
                                           unknown_states=self.reader.unknown_states)
            self._listening = listen_over_belief(self.fiser, obs, belief, self.n_worlds, self.rng, self.weigh,
                                                 excluded=self.handed, as_spoken=self.as_spoken)
            self._key = key
        return self._listening

    # -- the rule -----------------------------------------------------------------------------------------------
    def _fetch_steps(self, world, name: str) -> list[str]:
        """Go where it rests (unless there), open its receptacle if it is known to be closed, pick it up, move to
        the human, give."""
        if self.holding() == name:
            return ([] if self.here() == "human" else ["move to human"]) + [f"give {_say(name)} to human"]
        loc = world.location_of(name)
        steps = [f"move to {loc}"] if self.here() != loc else []
        c = world[name].container
        if c in world and world[c].openable and world[c].states.get("open") is False:
            steps.append(f"open {_say(c)}")  # a location's name reads as it is
        return steps + [self.pick_action(world, name), "move to human", f"give {_say(name)} to human"]

    def _reachable(self, world, name: str) -> bool:
        """A known thing the robot can go and fetch: it holds it, or it rests at a known location (hands empty)."""
        if self.holding() == name:
            return True
        obj = world[name]
        return (obj.movable and obj.container is not None and world.location_of(name) is not None
                and self.holding() is None)

    def options(self, world, listening) -> list[dict]:
        left = self.step_limit - self.steps
        out = []
        if listening.certain and not self.handed:
            target = self.fiser.act(self._certain_observation(listening)).target
            if target is not None and target in world and self._reachable(world, target):
                steps = self._fetch_steps(world, target)
                if len(steps) > left:
                    return []
                return [{"kind": "hand over", "what": target, "p": listening.p(target), "cost": len(steps),
                         "steps": steps, "rule": "fully known: fiser's decision"}]
        for name, p in listening.ranked_known():
            if name in self.handed or name not in world or not self._reachable(world, name):
                continue
            steps = self._fetch_steps(world, name)
            out.append({"kind": "hand over", "what": name, "p": p, "cost": len(steps), "steps": steps})
        at = self.here()
        seen = self.reader.seen
        if at in world and world[at].is_location:
            here = [at] if at not in seen else [n for n in world.contents(at) if world[n].is_receptacle]
            for c in here:
                o = world[c]
                if c in seen or not (o.openable and not o.is_open):
                    continue
                p = listening.unseen_in.get(c, 0.0)
                if p > 0:
                    out.append({"kind": "open", "what": c, "p": p, "cost": 1 + self.finish,
                                "steps": [f"open {_say(c)}"]})
        for loc in self.reader.locations:
            if loc == at:
                continue
            p = listening.unseen_in.get(loc, 0.0)
            if p <= 0:
                continue
            o = world[loc] if loc in world else None
            closed = o is not None and o.openable and not o.is_open and loc not in seen
            out.append({"kind": "look", "what": loc, "p": p, "cost": 1 + int(closed) + self.finish,
                        "steps": [f"move to {loc}"]})
        return [o for o in out if o["cost"] <= left]  # one that cannot finish within the game cannot pay

    def _certain_observation(self, listening):
        from ..episode import Observation
        obs = self.heard_observation()
        return Observation(obs.episode_id, self.as_spoken(listening.worlds[0]), obs.actions, obs.sentence)

    def next_action(self):
        from ..game.play import Move
        if self.queue:
            action, why = self.queue.pop(0)
            return Move(action, why)
        world = self.world()
        listening = self.listening()
        opts = self.options(world, listening)
        worth = [o for o in opts if 100 * o["p"] >= o["cost"]]
        if not worth:
            return Move("stop", {"rule": "no option pays for its steps", "belief": listening.to_info()})
        ratio = np.array([o["p"] / o["cost"] for o in worth])
        names = [f"{o['kind']}:{o['what']}" for o in worth]
        best = worth[order(ratio, names)[0]]
        why = {"option": {k: best[k] for k in ("kind", "what", "p", "cost")}, "belief": listening.to_info(),
               "others": [{"kind": o["kind"], "what": o["what"], "p": round(o["p"], 4), "cost": o["cost"]}
                          for o in sorted(worth, key=lambda o: -o["p"] / o["cost"])[1:4]]}
        if "rule" in best:
            why["rule"] = best["rule"]
        steps = list(best["steps"])
        if best["kind"] == "hand over":
            self.handed.append(best["what"])
        self.queue = [(a, None) for a in steps[1:]]
        return Move(steps[0], why)
