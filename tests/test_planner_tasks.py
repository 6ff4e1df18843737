"""The grounded planner for every task kind (planning/tasks.py): tiny hand-made worlds, exact plans; the oracle on
the whole benchmark's dev files, judged by the game."""
import pytest

from symbolic_fiser.demo.scene import all_locations
from symbolic_fiser.logic.domain import DomainError
from symbolic_fiser.planning.bfs import plan_handover
from symbolic_fiser.planning.robot_domain import load_robot_domain, parse_robot_domain
from symbolic_fiser.planning.strips import Task
from symbolic_fiser.kinds import BRING_ME, CHANGE_STATE, KINDS, MOVE_TO, kind_of
from symbolic_fiser.planning.tasks import (Job, expert_plan, job_task, pair_lengths, pairs_of, plan_job,
                                           plan_task, tools_for)
from symbolic_fiser.world import world_from_dict
from conftest import full_dev_files, needs_dev, needs_full_dev

TOGGLEABLE = ("stove", "microwave", "oven", "dishwasher", "refrigerator", "sink")


def obj(cls, type_, where, rel="ontop", abilities=(), **states):
    d = {"class": cls, "subclass": type_, "type": type_, "ability": list(abilities), "states": dict(states)}
    if where is not None:
        d[rel] = where
    return d


def world(toggled=(), closed=("cabinet", "microwave", "oven", "dishwasher", "refrigerator"), human=None, **objs):
    """The 16 locations (closed: `closed`; switched on: `toggled`; every one cleanable by a rag or a broom) and
    `objs`."""
    locs = all_locations(**{n: {"open": n not in closed} for n in ("cabinet", "microwave", "oven", "dishwasher",
                                                                  "refrigerator")})
    for n, d in locs.items():
        d["ability"] += ["rag-cleanable", "broom-cleanable"]
        if n in TOGGLEABLE:
            d["ability"].append("toggleable")
            d["states"]["toggled"] = n in toggled
    locs.update(objs)
    return world_from_dict(locs, human_holding=human)


def apple(where, rel="ontop", **states):
    return obj("FOOD", "apple", where, rel, ("cookable", "freezable", "sliceable"),
               **{"cooked": False, "frozen": False, "sliced": False, **states})


def knife(where, rel="ontop"):
    return obj("TOOL", "knife", where, rel)


def rag(where, rel="ontop", soaked=False):
    return obj("TOOL", "rag", where, rel, ("soakable",), soaked=soaked)


def box(where, rel="ontop", open=False, inside=True):
    return obj("RECEPTACLE", "box", where, rel, ("has-inside" if inside else "has-ontop", "openable"), open=open)


def shirt(where, rel="ontop", dusty=True):
    return obj("THING", "shirt", where, rel, ("dustyable", "soakable", "rag-cleanable"), dusty=dusty, soaked=False)


def plan(w, kind, x, arg=None, **kw):
    p = plan_task(w, kind, [(x, arg)], **kw)
    return None if p is None else p.actions


# -- put X into / onto D -----------------------------------------------------------------------------------------
def test_move_to_a_location():
    w = world(**{"apple#0": apple("table")})
    assert plan(w, "move_to", "apple#0", "countertop") == [
        "move to table", "pick up apple", "move to countertop", "put apple onto countertop"]
    # a closed location is opened before the put
    assert plan(w, "move_to", "apple#0", "cabinet") == [
        "move to table", "pick up apple", "move to cabinet", "open cabinet", "put apple into cabinet"]


def test_move_to_a_closed_receptacle_in_a_closed_location():
    w = world(**{"apple#0": apple("table"), "box#0": box("cabinet", "inside")})
    assert plan(w, "move_to", "apple#0", "box#0") == [
        "move to table", "pick up apple", "move to cabinet", "open cabinet", "open box", "put apple into box"]
    # onto a receptacle that holds things on top: no opening
    w = world(**{"apple#0": apple("table"), "tray#0": box("sofa", inside=False)})
    assert plan(w, "move_to", "apple#0", "tray#0") == [
        "move to table", "pick up apple", "move to sofa", "put apple onto box"]


def test_move_to_where_it_already_is_and_impossible_moves():
    w = world(**{"apple#0": apple("table"), "box#0": box("table"), "box#1": box("sofa", open=True)})
    assert plan(w, "move_to", "apple#0", "table") == []
    assert plan(w, "move_to", "box#0", "box#1") is None  # no receptacle into a receptacle
    assert plan(w, "move_to", "table", "sofa") is None  # a location does not move
    assert plan(w, "move_to", "box#0", "sofa") == ["move to table", "pick up box 0", "move to sofa",
                                                    "put box 0 onto sofa"]
    with pytest.raises(ValueError, match="unknown destination"):
        plan(w, "move_to", "apple#0", "attic")


def test_move_from_a_receptacle_to_its_own_location():
    w = world(**{"apple#0": apple("box#0", "inside"), "box#0": box("sofa", open=True)})
    assert plan(w, "move_to", "apple#0", "sofa", robot_at=None) == [
        "move to sofa", "pick up apple from box", "put apple onto sofa"]


# -- take X from human -------------------------------------------------------------------------------------------
def test_take_from_human_to_move_it():
    w = world(human="apple#0", **{"apple#0": apple(None)})
    assert plan(w, "move_to", "apple#0", "table") == [
        "move to human", "take apple from human", "move to table", "put apple onto table"]


def test_an_object_in_a_receptacle_the_human_holds_is_within_reach():
    w = world(human="box#0", **{"apple#0": apple("box#0", "inside"), "box#0": box(None, open=True)})
    assert plan_handover(w, ["apple#0"]) is None  # the v2 hand-over planner cannot reach it
    # take the box, put it down on the nearest surface (here: where the robot stands), take the apple out
    assert plan(w, "bring_me", "apple#0") == [
        "move to human", "take box from human", "move to floor", "put box onto floor", "pick up apple from box",
        "move to human", "give apple to human"]
    assert plan(w, "move_to", "apple#0", "table") == [
        "move to human", "take box from human", "move to table", "put box onto table", "pick up apple from box",
        "put apple onto table"]


# -- slice X with K ----------------------------------------------------------------------------------------------
def test_slice_needs_a_knife_in_hand():
    w = world(**{"apple#0": apple("table"), "knife#0": knife("table")})
    assert plan(w, "change_state", "apple#0", "slice") == ["move to table", "pick up knife", "slice apple with knife"]
    assert plan(w, "change_state", "apple#0", "slice", robot_at="table", holding=None) == [
        "pick up knife", "slice apple with knife"]
    held = world(**{"apple#0": apple("table"), "knife#0": knife(None)})
    assert plan(held, "change_state", "apple#0", "slice", robot_at="table", holding="knife#0") == [
        "slice apple with knife"]
    assert plan(world(**{"apple#0": apple("table")}), "change_state", "apple#0", "slice") is None  # no knife


def test_slice_needs_the_object_directly_on_a_location():
    # in the (open) refrigerator: it must come out onto a location that holds things on top first
    w = world(closed=(), **{"apple#0": apple("refrigerator", "inside"), "knife#0": knife("table")})
    assert plan(w, "change_state", "apple#0", "slice") == [
        "move to refrigerator", "pick up apple", "move to table", "put apple onto table", "pick up knife",
        "slice apple with knife"]
    # in a bowl on the table: taken out onto the table itself
    w = world(**{"apple#0": apple("box#0", "inside"), "box#0": box("table", open=True), "knife#0": knife("table")})
    assert plan(w, "change_state", "apple#0", "slice") == [
        "move to table", "pick up apple from box", "put apple onto table", "pick up knife", "slice apple with knife"]


def test_slice_takes_the_nearest_knife_ties_by_name():
    w = world(**{"apple#0": apple("table"), "knife#0": knife("cabinet", "inside"), "knife#1": knife("table"),
                 "knife#2": knife("table")})
    p = plan_task(w, "change_state", [("apple#0", "slice")])
    assert p.tool == "knife#1" and p.actions == ["move to table", "pick up knife 1", "slice apple with knife 1"]
    assert tools_for(w, Job(CHANGE_STATE, "apple#0", "slice")) == ["knife#0", "knife#1", "knife#2"]


# -- heat, cool, soak: appliances switched on --------------------------------------------------------------------
def test_heat_needs_the_appliance_on_and_an_empty_hand():
    w = world(**{"apple#0": apple("stove")})
    assert plan(w, "change_state", "apple#0", "heat") == ["move to stove", "toggle on stove", "heat apple"]
    on = world(toggled=("stove",), **{"apple#0": apple("stove"), "knife#0": knife(None)})
    assert plan(on, "change_state", "apple#0", "heat") == ["move to stove", "heat apple"]
    # holding something: put it down first (heating needs an empty hand)
    assert plan(on, "change_state", "apple#0", "heat", robot_at="stove", holding="knife#0") == [
        "put knife onto stove", "heat apple"]
    # in a closed microwave: heat needs no opening (the object is in it), only the power
    w = world(**{"apple#0": apple("microwave", "inside")})
    assert plan(w, "change_state", "apple#0", "heat") == ["move to microwave", "toggle on microwave", "heat apple"]


def test_heat_switches_the_appliance_off():
    w = world(toggled=("stove",), **{"apple#0": apple("stove")})
    task = job_task(w, Job(CHANGE_STATE, "apple#0", "heat"))
    heat = next(op for op in task.operators if op.name == "heat apple")
    assert ("is", "stove", "toggled", True) in heat.preconditions
    assert ("is", "stove", "toggled", False) in heat.add_effects
    assert ("is", "apple#0", "cooked", True) in heat.add_effects
    assert ("is", "apple#0", "frozen", False) in heat.add_effects
    assert "hand-empty" in {f[0] for f in heat.preconditions}


def test_cool_needs_the_refrigerator_on_and_the_object_inside():
    w = world(toggled=("refrigerator",), **{"apple#0": apple("table")})
    assert plan(w, "change_state", "apple#0", "cool") == [
        "move to table", "pick up apple", "move to refrigerator", "open refrigerator", "put apple into refrigerator",
        "cool apple"]
    off = world(closed=(), **{"apple#0": apple("refrigerator", "inside")})
    assert plan(off, "change_state", "apple#0", "cool") == [
        "move to refrigerator", "toggle on refrigerator", "cool apple"]
    # already frozen: nothing to do
    assert plan(world(**{"apple#0": apple("table", frozen=True)}), "change_state", "apple#0", "cool") == []


def test_soak_needs_the_sink_on_and_switches_it_off():
    w = world(**{"rag#0": rag("sink", "inside")})
    assert plan(w, "change_state", "rag#0", "soak") == ["move to sink", "toggle on sink", "soak rag"]
    w = world(toggled=("sink",), **{"rag#0": rag("table")})
    assert plan(w, "change_state", "rag#0", "soak") == ["move to table", "pick up rag", "move to sink",
                                                        "put rag into sink", "soak rag"]
    task = job_task(w, Job(CHANGE_STATE, "rag#0", "soak"))
    soak = next(op for op in task.operators if op.name == "soak rag")
    assert ("is", "sink", "toggled", True) in soak.preconditions
    assert ("is", "sink", "toggled", False) in soak.add_effects
    assert plan(w, "change_state", "rag#0", "heat") is None  # a rag cannot be heated


# -- clean X with T ----------------------------------------------------------------------------------------------
def test_clean_needs_a_soaked_valid_tool():
    w = world(**{"shirt#0": shirt("bed"), "rag#0": rag("table")})
    assert plan(w, "change_state", "shirt#0", "clean") == [
        "move to table", "pick up rag", "move to sink", "put rag into sink", "toggle on sink", "soak rag",
        "pick up rag", "move to bed", "clean shirt with rag"]
    soaked = world(**{"shirt#0": shirt("bed"), "rag#0": rag("table", soaked=True)})
    assert plan(soaked, "change_state", "shirt#0", "clean") == [
        "move to table", "pick up rag", "move to bed", "clean shirt with rag"]
    assert plan(world(**{"shirt#0": shirt("bed", dusty=False)}), "change_state", "shirt#0", "clean") == []


def test_only_the_tool_named_t0_cleans():
    w = world(**{"shirt#0": shirt("bed"), "rag#1": rag("table", soaked=True)})
    assert tools_for(w, Job(CHANGE_STATE, "shirt#0", "clean")) == []
    assert plan(w, "change_state", "shirt#0", "clean") is None


def test_clean_reaches_the_object_directly_at_the_location():
    # in a box on the bed: taken out onto the bed to be cleaned
    w = world(**{"shirt#0": shirt("box#0", "inside"), "box#0": box("bed", open=True),
                 "rag#0": rag("bed", soaked=True)})
    assert plan(w, "change_state", "shirt#0", "clean") == [
        "move to bed", "pick up shirt from box", "put shirt onto bed", "pick up rag", "clean shirt with rag"]


def test_clean_a_location_with_a_tool_that_needs_no_soaking():
    w = world(**{"broom#0": obj("TOOL", "broom", "table")})
    floor = w["floor"].with_state("stained", True)
    w = w.with_object(floor)
    assert plan(w, "change_state", "floor", "clean", robot_at=None) == [
        "move to table", "pick up broom", "move to floor", "clean floor with broom"]


# -- toggle, open ------------------------------------------------------------------------------------------------
def test_toggle_on_a_thing_directly_at_a_location():
    scanner = obj("THING", "scanner", "shelf", "ontop", ("toggleable",), toggled=False)
    w = world(**{"scanner#0": scanner})
    assert plan(w, "change_state", "scanner#0", "toggle") == ["move to shelf", "toggle on scanner"]
    # in a box on the shelf: out of reach of the switch until it is put directly on the shelf
    s2 = obj("THING", "scanner", "box#0", "inside", ("toggleable",), toggled=False)
    w = world(**{"scanner#0": s2, "box#0": box("shelf", open=True)})
    assert plan(w, "change_state", "scanner#0", "toggle") == [
        "move to shelf", "pick up scanner from box", "put scanner onto shelf", "toggle on scanner"]
    assert plan(world(**{"apple#0": apple("table")}), "change_state", "apple#0", "toggle") is None


def test_open_a_receptacle():
    w = world(**{"box#0": box("cabinet", "inside")})
    assert plan(w, "change_state", "box#0", "open") == ["move to cabinet", "open cabinet", "open box"]
    with pytest.raises(ValueError, match="unknown change_state verb"):
        plan(w, "change_state", "box#0", "paint")


# -- the task entry point ----------------------------------------------------------------------------------------
def test_shortest_pair_wins_and_ties_go_to_the_name():
    w = world(**{"apple#0": apple("cabinet", "inside"), "apple#1": apple("table"), "apple#2": apple("sofa")})
    assert plan_task(w, "move_to", [("apple#0", "bed"), ("apple#2", "bed")]).target == "apple#2"
    p = plan_task(w, "move_to", [("apple#2", "bed"), ("apple#1", "bed")])
    assert (p.target, p.argument) == ("apple#1", "bed")  # same length: the name decides, not the order
    assert plan_task(w, BRING_ME, []) is None
    assert pair_lengths(w, "move_to", [("apple#1", "bed"), ("apple#0", "bed"), ("apple#1", "apple#1")]) == {
        ("apple#1", "bed"): 4, ("apple#0", "bed"): 5}
    assert plan_job(w, Job(MOVE_TO, "apple#1", "bed")).actions == plan_task(w, "move_to",
                                                                                     [("apple#1", "bed")]).actions
    with pytest.raises(ValueError, match="unknown task kind"):
        plan_task(w, "juggle", [("apple#0", None)])


def test_holding_the_receptacle_of_the_target():
    w = world(**{"apple#0": apple("box#0", "inside"), "box#0": box(None)})
    assert plan_handover(w, ["apple#0"], robot_at="bed", holding="box#0") is None  # beyond the v2 planner
    assert plan(w, "bring_me", "apple#0", robot_at="bed", holding="box#0") == [
        "put box onto bed", "open box", "pick up apple from box", "move to human", "give apple to human"]


def test_bring_me_is_the_hand_over_plan():
    w = world(**{"apple#0": apple("box#0", "inside"), "box#0": box("cabinet", "inside")})
    assert plan(w, "bring_me", "apple#0") == plan_handover(w, ["apple#0"]).actions == [
        "move to cabinet", "open cabinet", "open box", "pick up apple from box", "move to human",
        "give apple to human"]


def test_robot_domain_errors_name_file_and_line():
    with pytest.raises(DomainError, match="hand must be one of"):
        parse_robot_domain("action heat cookable grabby stove in-or-on - +cooked -\n", "x.txt")
    with pytest.raises(DomainError) as e:
        parse_robot_domain("goal toggle +toggled\ngoal heat cooked\n", "x.txt")
    assert e.value.line == 2 and e.value.source == "x.txt"
    d = load_robot_domain()
    assert d.goal("clean") == (("dusty", False), ("stained", False))
    assert d.cleaning_tools(("dustyable", "rag-cleanable", "hand_towel-cleanable")) == ["rag#0", "hand_towel#0"]


# -- the benchmark's episodes ------------------------------------------------------------------------------------
@needs_dev
def test_v2_bring_me_plans_equal_the_hand_over_planner(dev_episodes):
    for ep in dev_episodes:
        w, t = ep.observation.world, ep.truth
        assert plan_task(w, "bring_me", pairs_of(t)).actions == plan_handover(w, t.meant).actions, ep.id


def _replay(path, actions, limit):
    from symbolic_fiser.game import GameEnv
    env = GameEnv(path, fully=True, step_limit=limit)
    env.reset()
    reward, done = None, False
    for a in actions:
        _, reward, done, _ = env.step(a)
        if done:
            break
    return done and reward is not None and reward > 0


@needs_full_dev
def test_oracle_reaches_every_full_dev_goal_within_the_demo_length():
    from symbolic_fiser.agents import registry
    from symbolic_fiser.episode import load_episode
    oracle = registry.get("oracle")
    kinds = set()
    for path in full_dev_files():
        ep = load_episode(path)
        demo = list(ep.truth.demo_actions)
        d = oracle.act(ep.observation, ep.truth)
        kinds.add(ep.truth.kind)
        assert len(d.actions) <= len(demo), path.name
        assert (d.target, d.argument) in set(ep.truth.meant_pairs), path.name
        assert _replay(path, d.actions, len(demo)), path.name
    assert kinds == {"bring_me", "move_to", "change_state"}


@needs_full_dev
def test_expert_plan_is_the_demo_for_every_full_dev_hand_over():
    from symbolic_fiser.episode import load_episode
    for path in full_dev_files():
        ep = load_episode(path)
        if ep.truth.kind != "bring_me":
            continue
        demo = list(ep.truth.demo_actions)
        assert demo in [expert_plan(ep.observation.world, "bring_me", o).actions for o, _ in ep.truth.meant_pairs], \
            path.name


@needs_full_dev
def test_the_job_places_lose_no_plan_every_location_would_give():
    """The grounding lets the robot go only to the job's places (and one free surface); with every location of
    the scene the shortest plans have the same lengths."""
    from symbolic_fiser.episode import load_episode
    from symbolic_fiser.planning.bfs import search
    checked = 0
    for path in full_dev_files()[::4]:
        ep = load_episode(path)
        w, t = ep.observation.world, ep.truth
        for o, a in pairs_of(t):
            job = Job(kind_of(t.kind), o, a)
            for tool in tools_for(w, job) or [None]:
                for at in ("floor", None):
                    lengths = []
                    for every in (False, True):
                        task = job_task(w, job, tool, robot_at=at, every_place=every)
                        ops = None if task is None else search(task)
                        lengths.append(None if ops is None else len(ops))
                    assert lengths[0] == lengths[1], (path.name, o, a, tool, at)
                    checked += 1
    assert checked > 50


def test_the_job_places_lose_nothing_on_tiny_worlds():
    from symbolic_fiser.planning.bfs import search
    cases = [
        (world(human="box#0", **{"apple#0": apple("box#0", "inside"), "box#0": box(None, open=True)}),
         [Job(BRING_ME, "apple#0"), Job(MOVE_TO, "apple#0", "table")]),
        (world(closed=(), **{"apple#0": apple("refrigerator", "inside"), "knife#0": knife("cabinet", "inside")}),
         [Job(CHANGE_STATE, "apple#0", v) for v in ("slice", "heat", "cool")]),
        (world(**{"shirt#0": shirt("box#0", "inside"), "box#0": box("bed", open=True), "rag#0": rag("dishwasher",
                                                                                                 "inside")}),
         [Job(CHANGE_STATE, "shirt#0", "clean"), Job(MOVE_TO, "shirt#0", "oven")]),
    ]
    for w, jobs in cases:
        for job in jobs:
            for tool in tools_for(w, job) or [None]:
                for at in ("floor", "human", None):
                    a, b = (search(job_task(w, job, tool, robot_at=at, every_place=e)) for e in (False, True))
                    assert a is not None and len(a) == len(b), (job, tool, at)


@needs_full_dev
def test_plans_for_random_jobs_reach_their_goal_in_the_game_at_the_last_step():
    """Random jobs of every kind in full-dev scenes, made the game's goal (the file's meaning replaced): every
    plan found is played in GameEnv, and the goal is reached exactly at its last step (not before: the planner's
    goal test is the game's), each step applying."""
    import random

    from symbolic_fiser.episode import episode_from_dict, read_episode_json
    from symbolic_fiser.game import GameEnv
    rng = random.Random(24)
    played = {k: 0 for k in KINDS}
    for path in full_dev_files()[::6]:
        raw0 = read_episode_json(path)
        w = episode_from_dict(raw0, path=path).observation.world
        movables, locations = list(w.movables), list(w.locations)
        jobs = [Job(BRING_ME, rng.choice(movables)),
                Job(MOVE_TO, rng.choice(movables), rng.choice(locations)),
                Job(MOVE_TO, rng.choice(movables), rng.choice([m for m in movables
                                                                        if w[m].is_receptacle] or locations))]
        domain = load_robot_domain()
        for verb in ("slice", "heat", "cool", "soak", "clean", "toggle", "open"):
            a = domain.actions.get(verb)
            fits = [m for m in movables if (a.applies_to(w[m].abilities, w[m].is_receptacle) if a
                                            else domain.switches[verb][0] in w[m].abilities)]
            if fits:
                jobs.append(Job(CHANGE_STATE, rng.choice(fits), verb))
        for job in jobs:
            p = plan_job(w, job)
            if p is None or not p.actions:
                continue
            raw = {**raw0, "_meaning": [job.kind.name, {}, job.argument],
                   "_objects_in_meaning": [[job.obj, job.argument]]}
            env = GameEnv(path, fully=True, step_limit=None, raw=raw)
            env.reset()
            for i, a in enumerate(p.actions):
                ob, reward, done, _ = env.step(a)
                assert not ob.startswith("You are not able") and "understand" not in ob, (path.name, job, a, ob)
                assert done == (i == len(p.actions) - 1), (path.name, job, p.actions, i)
            assert reward > 0
            played[job.kind] += 1
    assert min(played.values()) >= 5, played
