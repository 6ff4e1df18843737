"""The goal's relevant objects and places (generation/operators.py `relevance`, read through type and subclass
indexes) are those of walking the world for each test (the reference below, the earlier code), on dev scenes."""
from __future__ import annotations

import random

from conftest import full_dev_files, needs_full_dev
from symbolic_fiser import logic
from symbolic_fiser.episode import load_episode
from symbolic_fiser.generation.operators import Relevance, _state_words, _terms, _with_containers, relevance
from symbolic_fiser.generation.kinds import Tasks
from symbolic_fiser.inference.pair_rewards import _tasks
from symbolic_fiser.world import World


def _reference_relevance(world: World, subgoals, tasks: Tasks | None = None) -> Relevance:
    w = world

    def first_subclass(t: str):
        return w[f"{t}#0"].subclass if f"{t}#0" in w else None

    def matches(o, t: str) -> bool:
        return o.name == t or (o.type == t and "#" not in t)

    names: set[str] = set()
    movable: set[str] = set()
    pos: set[str] = set()

    def rel_types(t: str):
        sub = first_subclass(t)
        for o in w:
            if matches(o, t) or (sub is not None and o.subclass == sub):
                names.add(o.name)

    def rel_targets(x: str, y: str):
        sub = first_subclass(x) if x else None
        for o in w:
            if x and matches(o, x):
                (pos if o.is_location else movable).add(o.name)
            elif y and matches(o, y):
                if not o.is_location:
                    movable.add(o.name)
                pos.add(o.name)
            elif sub is not None and o.subclass == sub:
                movable.add(o.name)

    for sg in subgoals:
        x, y = _terms(sg)
        rel_types(x)
        if y:
            rel_types(y)
        rel_targets(x, y)
    extra = (tasks.state_relevance or {}) if tasks is not None else {}
    for word in sorted(_state_words(subgoals) & set(extra)):
        for t in extra[word]["movable"]:
            rel_types(t)
            rel_targets(t, "")
        for t in extra[word]["positions"]:
            rel_types(t)
            rel_targets("", t)
    names = _with_containers(w, names)
    places = tuple(o.name for o in w if (o.is_location or o.is_receptacle) and (o.name in names or o.name == "floor"))
    return Relevance(frozenset(names), places, frozenset(movable), tuple(o.name for o in w if o.name in pos))


@needs_full_dev
def test_relevance_equals_walking_the_world_on_dev_scenes():
    domain = logic.load_domain().goal_space("full")
    rnd = random.Random(4)
    n = 0
    for f in full_dev_files()[::6]:
        w = load_episode(f).observation.world
        goals = list(logic.ground_all_lazy(domain, w))
        for i in rnd.sample(range(len(goals)), min(6, len(goals))):
            for tasks in (_tasks(), None):
                got, ref = relevance(w, goals[i].subgoals, tasks), _reference_relevance(w, goals[i].subgoals, tasks)
                assert got == ref
                n += bool(ref.movable)
    assert n > 0


@needs_full_dev
def test_relevance_with_targets_of_the_subjects_subclass_on_dev_scenes():
    """Sub-goals whose target is of the subject's subclass (an object then matches two of the walk's tests: the
    first one decides), and concrete subjects and targets."""
    from symbolic_fiser.logic.subgoal import Subgoal
    n = 0
    for f in full_dev_files()[::10]:
        w = load_episode(f).observation.world
        by_sub: dict = {}
        for o in w:
            if not o.is_location and o.index == 0:
                by_sub.setdefault(o.subclass, []).append(o)
        for loc in [o for o in w if o.is_location][:6]:  # a location subject (a place), a location target
            for sg in (Subgoal("the", loc.type, None, None, None, subject=loc.name, subject_states=(("stained", False),)),
                       Subgoal("forall", loc.type, None, None, None, subject_states=(("dusty", False),))):
                assert relevance(w, [sg], _tasks()) == _reference_relevance(w, [sg], _tasks())
                n += 1
        for objs in by_sub.values():
            for a in objs[:3]:
                for b in objs[:3]:
                    for sg in (Subgoal("forall", a.type, "ontop", None, b.type),
                               Subgoal("the", a.type, "inside", b.name, b.type, subject=a.name)):
                        got, ref = relevance(w, [sg], _tasks()), _reference_relevance(w, [sg], _tasks())
                        assert got == ref
                        n += a.type != b.type
    assert n > 0
