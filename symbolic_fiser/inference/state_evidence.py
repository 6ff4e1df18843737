"""The human's state actions as evidence: P(action | a sub-goal that still needs states), for the likelihood.

A sub-goal's remaining states (`SubgoalCost.states`, planning/cost.py) say what the benchmark's human must still
do (its domain.pddl): slice with a knife in the hand, soak inside a sink switched on, heat in a microwave / oven /
stove switched on, cool inside the refrigerator, toggle, clean with a fitting tool (soaked first when it can
be), open or close. Under a sub-goal with such needs:

* a **state action** (`HumanAction.verb` in `STATE_EFFECTS`) is progress when it gives a needed object its state
  (uniform over the needed objects of that verb at the place where the human stands, else over all of them), or
  when it is a means: switching on the appliance a needed verb uses (uniform over the present appliances of its
  kind; the sink also for soaking a tool that must be soaked), soaking a cleaning tool a needed clean can use
  (uniform over those tools);
* a **pick** is progress when it fetches a tool a need can use, or an object that must be carried to its
  appliance (or onto a location, to slice it): Boltzmann over those by the cost of fetching them, as the v1
  fetch choice (`_softmax_fetch`);
* the **put** that ends such a pick: a tool may be put anywhere (no evidence); a carried object goes into or
  onto its appliance (or onto a location) with 1 − put_slip;
* a **close / open** is explained when a need asks for the object closed / open;
* a **trailing walk** (empty-handed, after the last put or state action) is explained when it ends where a
  needed object, a usable tool or the appliance lies (uniform over those places).

Each returns a probability in [0, 1] for one sub-goal; likelihood.py mixes them over the goal's sub-goals.
"""
from __future__ import annotations

import numpy as np

from ..planning.cost import CostModel, SubgoalCost
from ..planning.state_needs import load_state_means


def open_needs(cost: SubgoalCost, model: CostModel) -> tuple:
    """The states a sub-goal still needs, where an unfinished ∃x sub-goal's are those of *every* subject it may
    still take (`SubgoalCost.candidates`), not only the cheapest one the cost counts (`needed`): the human's
    planner may slice or clean any of them first. Other sub-goals: their `states`."""
    needs = cost.states
    if not needs or cost.exists_type is None or len(cost.candidates) < 2:
        return needs
    pairs = tuple(dict.fromkeys((n.key, n.value) for n in needs if n.obj in cost.needed))
    if not pairs:
        return needs
    extra = tuple(n for x in cost.candidates if x not in cost.needed for n in model.state_needs(x, pairs))
    return needs + extra if extra else needs


def state_act(cost: SubgoalCost, model: CostModel, a) -> float:
    """P(state action `a` | the human serves this sub-goal), in the world before `a` (`model`)."""
    needs = open_needs(cost, model)
    if not needs:
        return 0.0
    w = model.world
    direct = list(dict.fromkeys(n.obj for n in needs if n.verb == a.verb))
    if a.target in direct:
        here = [x for x in direct if model.where(x)[0] == a.location]
        return 1.0 / len(here if a.target in here else direct)
    means = load_state_means()
    target_type = w[a.target].type
    if a.verb == "toggle_on":
        kinds = set()
        for n in needs:
            app = means.appliances.get(n.verb)
            if app is not None and app.switch_on and target_type in app.types:
                kinds.add(app.types)
        if any(_unsoaked(w[t]) for t in model.state_tools(needs)):
            soak = means.appliances.get("soak")
            if soak is not None and target_type in soak.types:
                kinds.add(soak.types)
        if kinds:
            present = {x for types in kinds for x in types if x in w}
            return 1.0 / max(1, len(present))
        return 0.0
    if a.verb == "soak":
        tools = [t for t in model.state_tools(needs) if _unsoaked(w[t])]
        if a.target in tools:
            return 1.0 / len(tools)
    return 0.0


def state_pick(cost: SubgoalCost, model: CostModel, target: str, at: str | None, beta: float) -> float:
    """P(the human picks up `target` next to serve the sub-goal's remaining states), at the chunk start."""
    needs = open_needs(cost, model)
    if not needs:
        return 0.0
    options = list(model.state_tools(needs))
    options += [n.obj for n in needs if model.must_move(n) and n.obj not in options and model.world[n.obj].movable]
    options = list(dict.fromkeys(options))
    if target not in options:
        return 0.0
    costs = np.array([model.fetch_cost(x, at) for x in options], dtype=float)
    wts = np.exp(-beta * (costs - costs.min()))
    return float(wts[options.index(target)] / wts.sum())


def state_put(cost0: SubgoalCost, model0: CostModel, a, world, slip: float) -> float:
    """P(the put `a` | the pick before it served the sub-goal's states (`cost0`, `model0`: at the chunk start))."""
    if a.target in model0.state_tools(cost0.states):
        return 1.0
    means = load_state_means()
    c = world[a.container]
    for n in open_needs(cost0, model0):
        if n.obj != a.target:
            continue
        app = means.appliances.get(n.verb)
        if app is not None and c.type in app.types and (app.relation == "any" or app.relation == a.relation):
            return 1 - slip
        if n.verb in means.on_location and c.is_location and a.relation == "ontop":
            return 1 - slip
    return slip


def state_close(cost: SubgoalCost, a) -> bool:
    """Is the open / close `a` a needed state (``open`` or ``not open``) of the sub-goal?"""
    return any(n.obj == a.target and n.verb == a.verb for n in cost.states)


def state_places(cost: SubgoalCost, model: CostModel) -> set:
    """The places a walk may lead to next for the sub-goal's states: where the needed objects and the usable
    tools lie, and the appliances of the needs that must be carried there."""
    needs = cost.states
    if not needs:
        return set()
    out = set()
    for n in needs:
        loc = model.where(n.obj)[0]
        if loc is not None:
            out.add(loc)
        app = load_state_means().appliances.get(n.verb)
        if app is not None:
            a = model.appliance(n.verb)
            if a is not None:
                out.add(a)
    for t in model.state_tools(needs):
        loc = model.fetch(t).location
        if loc is not None:
            out.add(loc)
    return out


def state_walk(cost: SubgoalCost, model: CostModel, dest: str | None) -> float:
    places = state_places(cost, model)
    return (1.0 / len(places)) if dest in places else 0.0


def _unsoaked(obj) -> bool:
    return "soakable" in obj.abilities and not obj.states.get("soaked", False)
