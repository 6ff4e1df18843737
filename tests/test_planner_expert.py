"""The benchmark's expert recipe (planning/expert.py): what the episode files hold in demo_actions."""
import pytest

from symbolic_fiser.logic.domain import DomainError
from symbolic_fiser.planning.expert import expert_demo, load_expert, parse_expert
from symbolic_fiser.planning.tasks import pairs_of, plan_task
from conftest import full_dev_files, needs_dev, needs_full_dev
from test_planner_tasks import apple, box, knife, obj, rag, shirt, world


def test_the_recipe_reads_the_scene_as_it_starts():
    # the knife is in the cabinet the apple came from: the recipe opens the cabinet again (a wasted step)
    w = world(**{"apple#0": apple("cabinet", "inside"), "knife#0": knife("cabinet", "inside")})
    assert expert_demo(w, "change_state", "apple#0", "slice") == [
        "move to cabinet", "open cabinet", "pick up apple", "move to table", "put apple onto table",
        "move to cabinet", "open cabinet", "pick up knife", "move to table", "slice apple with knife"]
    # the planner: shortest (one "open cabinet"; the robot's own place, the floor, as the surface)
    assert len(plan_task(w, "change_state", [("apple#0", "slice")])) == 9


def test_move_to_bring_me_and_switches():
    w = world(**{"apple#0": apple("box#0", "inside"), "box#0": box("sofa"), "box#1": box("cabinet", "inside")})
    assert expert_demo(w, "bring_me", "apple#0") == [
        "move to sofa", "open box 0", "pick up apple from box 0", "move to human", "give apple to human"]
    assert expert_demo(w, "move_to", "apple#0", "box#1") == [
        "move to sofa", "open box 0", "pick up apple from box 0", "move to cabinet", "open cabinet", "open box 1",
        "put apple into box 1"]
    assert expert_demo(w, "change_state", "box#1", "open") == ["move to cabinet", "open cabinet", "open box 1"]


def test_cool_heat_soak_clean():
    w = world(toggled=("refrigerator",), **{"apple#0": apple("table"), "rag#0": rag("bed"),
                                            "shirt#0": shirt("sofa")})
    assert expert_demo(w, "change_state", "apple#0", "cool") == [
        "move to table", "pick up apple", "move to refrigerator", "open refrigerator", "put apple into refrigerator",
        "close refrigerator", "cool apple"]
    assert expert_demo(w, "change_state", "apple#0", "heat") == [
        "move to table", "pick up apple", "move to stove", "put apple onto stove", "toggle on stove", "heat apple"]
    assert expert_demo(w, "change_state", "shirt#0", "clean") == [
        "move to sofa", "pick up shirt", "move to table", "put shirt onto table", "move to bed", "pick up rag",
        "move to sink", "put rag into sink", "toggle on sink", "soak rag", "pick up rag", "move to table",
        "clean shirt with rag"]
    # a tool the scene lacks, an object in someone's hands: no demonstration
    assert expert_demo(world(**{"apple#0": apple("table")}), "change_state", "apple#0", "slice") is None
    assert expert_demo(world(human="apple#0", **{"apple#0": apple(None)}), "bring_me", "apple#0") is None


def test_expert_data():
    d = load_expert()
    assert d.tool("clean", "tableware") == "dishtowel#0" and d.tool("clean", "clothing") == "rag#0"
    with pytest.raises(DomainError) as e:
        parse_expert("surface table\nplace heat\n", "e.txt")
    assert e.value.line == 2


def _demo_is_a_recipe(ep):
    t = ep.truth
    return list(t.demo_actions) in [expert_demo(ep.observation.world, t.kind or "bring_me", o, a)
                                    for o, a in pairs_of(t)]


@needs_dev
def test_recipe_is_every_v2_demo(dev_episodes):
    for ep in dev_episodes:
        assert _demo_is_a_recipe(ep), ep.id


@needs_full_dev
def test_recipe_is_every_full_dev_demo():
    from symbolic_fiser.episode import load_episode
    for path in full_dev_files():
        assert _demo_is_a_recipe(load_episode(path)), path.name
