"""Hand-over rewards exactly as the episode generator scores them (spec section 5, step 4).

The speaker's P(m | g) depends on the reward of every useful object, and the benchmark's (and our generator's)
relaxed cost has operator-order quirks for goals whose target is a movable receptacle (the carry tie, the first
branch of "some y": `generation/relaxed.py`). That order is a random permutation per episode, unknown to the
robot, so the rewards of such a goal are a *mixture*: we draw `samples` location orders (a fixed seed, so the
agent is deterministic), score the goal with the generator's own `usefulness` under each, and merge identical
reward tables. An order that answers every question the relaxed cost asked of an earlier order the same way
(`generation.relaxed.TracedOrder`) gives that order's table without being scored again.
A goal whose targets are all locations has one table (the order plays no part).

`evidence` (optional, `ModelConfig.order_evidence`): a function order → log P(human's actions | goal, order)
(`inference.order_evidence.order_loglik`); the sampled orders are then weighted ∝ exp(evidence) instead of
equally, since the quirks shape the human's plan too. Orders that answer every question asked of an earlier one
(by the rewards and by the evidence) the same way share its table and its evidence.

`RewardMixture`: ``components`` = [(weight, {name: reward})], weights summing to 1.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..generation.relaxed import HandoverMemo, TracedOrder, location_order
from ..generation.useful import usefulness
from ..world import World

#: location orders drawn per order-sensitive goal
ORDER_SAMPLES = 8


@dataclass(frozen=True)
class RewardMixture:
    components: tuple[tuple[float, dict], ...]

    def mean_useful(self) -> dict[str, float]:
        """name → P(useful | goal) over the orders."""
        out: dict[str, float] = {}
        for w, r in self.components:
            for x in r:
                out[x] = out.get(x, 0.0) + w
        return out


def order_sensitive(world: World, subgoals) -> bool:
    """Does the generator's relaxed cost of this goal depend on the (unknown) location order?"""
    for sg in subgoals:
        if sg.target is None:
            return True
        if not world[sg.target].is_location:
            return True
    return False


def generator_rewards(world: World, initial_world: World, subgoals, remaining: int,
                      samples: int = ORDER_SAMPLES, seed: int = 0,
                      memo: HandoverMemo | None = None, evidence=None) -> RewardMixture:
    """The generator's useful objects and rewards for `subgoals` on `world` (the robot's current world).
    `initial_world`: the world before the human acted (the generator draws its order over that world's relevant
    locations); `remaining`: an estimate of the human's remaining plan length (scores the holders of relevant
    objects, which are almost never useful). `memo`: a `HandoverMemo` of `world` to share hand-over work
    between the goals of one world (the tables are the same without it). `evidence`: order → log-likelihood of
    the human's actions under it (None: equal weights)."""
    subgoals = tuple(subgoals)
    if not order_sensitive(world, subgoals):
        return RewardMixture(((1.0, usefulness(world, subgoals, remaining, {}, memo).useful_rewards()),))
    rng = np.random.default_rng(seed)
    orders = [location_order(initial_world, subgoals, rng) for _ in range(samples)]
    # the score depends on the order only through the questions the relaxed cost asks of it: an order that
    # answers all of them as an earlier one did gives the same table (exactly), so it is not scored again
    drawn = _per_order(orders, lambda traced: usefulness(world, subgoals, remaining, traced, memo).useful_rewards())
    keys = [tuple(sorted(r.items())) for r in drawn]
    if evidence is None:
        return _merge(keys, drawn, [1.0 / samples] * samples)
    if len(set(keys)) == 1:  # every order gives the same table: the weights do not matter
        return RewardMixture(((1.0, drawn[0]),))
    # the evidence, like the tables, is computed once per distinct answer to its own questions
    ll = np.array(_per_order(orders, lambda traced: float(evidence(traced))))
    w = np.exp(ll - ll.max())
    w /= w.sum()
    return _merge(keys, drawn, w.tolist())


def _per_order(orders, fn) -> list:
    """fn(order) for each order, traced (`TracedOrder`): an order that agrees with an earlier one on every
    question `fn` asked of it gets that order's value without calling `fn` again."""
    seen: list[tuple[TracedOrder, object]] = []
    out = []
    for order in orders:
        v = next((value for traced, value in seen if traced.agrees(order)), None)
        if v is None:
            traced = TracedOrder(order)
            v = fn(traced)
            seen.append((traced, v))
        out.append(v)
    return out


def _merge(keys, tables, weights) -> RewardMixture:
    """One component per distinct table, its weight the sum of the weights of the orders that gave it (in the
    order the tables were first drawn)."""
    merged: dict[tuple, list] = {}
    for key, r, wk in zip(keys, tables, weights):
        if key in merged:
            merged[key][0] += wk
        else:
            merged[key] = [wk, r]
    return RewardMixture(tuple((wk, r) for wk, r in merged.values()))
