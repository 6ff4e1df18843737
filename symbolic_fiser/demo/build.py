"""Build the demo's embedded episodes: small hand-designed scenes written in the v2 episode schema.

    python3 -m symbolic_fiser.demo.build [--out DIR]

Each episode is specified by hand (scene, the human's actions, the goal, what the human meant and said); the
builder derives the rest the way the benchmark defines it: the current world by replaying the human's actions,
A(u) / A(m) / A(g) / A(r) by matching descriptions against the current world, the level from spec section 6, the
expert's demo actions with the project's own planner, and the texts. The episode generator (issue 5) will replace
these with generated ones.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..actions.human import HumanAction, replay
from ..actions.robot import Simulator
from ..language.speaking import hardness_level
from ..planning.bfs import expert_actions, plan_handover
from ..world import World, obj_to_dict, world_from_dict
from . import EPISODES_DIR
from .scene import all_locations, receptacle, thing

PREFIX = "\nThe human agent has taken a list of actions towards a goal, which includes:\n"


def matches(world: World, name: str, desc: dict) -> bool:
    """Is the object `name` described by `desc` ({type|subclass|class|inside|ontop|<state>: value})?"""
    o = world[name]
    for key, value in desc.items():
        if key in ("type", "subclass"):
            if getattr(o, key) != value:
                return False
        elif key == "class":
            if o.cls != value:
                return False
        elif key in ("inside", "ontop"):
            if not (o.relation == key and o.container == value):
                return False
        elif o.states.get(key) != value:
            return False
    return True


def described(world: World, desc: dict) -> list[str]:
    return [o.name for o in world if o.movable and o.name != world.human_holding and matches(world, o.name, desc)]



def _act(name: str, *args: str) -> dict:
    return {"name": name, "arguments": ["h", *args]}


def make_episode(*, goal_idx: int, task_idx: int, objects: dict, actions: list[dict], rest_of_plan: list[dict],
                 goal: str, subgoal: str, useful: list[str], meaning: dict, utterance: dict, sentence: str) -> dict:
    """One v2 episode dict from a hand-written specification (see the module docstring)."""
    w0 = world_from_dict(objects)
    typed = [HumanAction.from_dict(a) for a in actions]
    world = replay(w0, typed)[-1]
    assert world.human_holding is None, "the human stops with an empty hand"
    meant = described(world, meaning)
    in_utt = described(world, utterance)
    assert meant and set(meant) <= set(useful), "a meaning matches only useful objects (spec section 5)"
    level = hardness_level(useful, meant, in_utt, meant)
    demo = expert_actions(world, plan_handover(world, meant, robot_at=None).target)  # nearest member of A(m)
    sim = Simulator()
    state = sim.start(world)
    feedback = []
    for text in demo:
        r = sim.step(state, text)
        state = r.state
        feedback.append(f"{text} [SEP] {r.message}")
    obs = [" [SEP] ".join(feedback[:i]) for i in range(len(feedback))]

    def pairs(names):
        return [[n, None] for n in names]

    return {
        "goal_idx": goal_idx,
        "task_idx": task_idx,
        "initial_object_dict": objects,
        "current_object_dict": {n: obj_to_dict(world[n]) for n in objects},
        "_goal": goal,
        "action_list": actions,
        "_meaning": ["bring_me", meaning, None],
        "utterance": ["bring_me", utterance, None],
        "_possible_solution": actions + rest_of_plan,
        "_objects_in_utterance": pairs(in_utt),
        "_objects_in_meaning": pairs(meant),
        "_useful_objects": pairs(useful),
        "level": level,
        "_rsa_meaning": ["bring_me", meaning, None],
        "_objects_in_rsa_meaning": pairs(meant),
        "_subgoal": subgoal,
        "demo_actions": demo,
        "demo_observations_partially": obs,
        "demo_observations_fully": obs,
        "task_description": PREFIX + "".join(a.narration() + "\n" for a in typed)
                            + f"Human stops and says, '{sentence}'\n",
    }


# -- the episodes ---------------------------------------------------------------------------------------------
def boxing_books() -> dict:
    """Goal 2: the human boxes notebooks; two are left (on the bed, on the sofa); 'that' means the one on the bed."""
    objs = all_locations(cabinet={"open": False}, refrigerator={"open": False})
    objs.update({
        "box#0": receptacle("box", "table", color="blue"),
        "package#0": receptacle("package", "shelf", color="green", size="large"),
        "notebook#0": thing("THING", "paper_product", "notebook", "bed", dusty=True),
        "notebook#1": thing("THING", "paper_product", "notebook", "package#0", "inside"),
        "notebook#2": thing("THING", "paper_product", "notebook", "sofa"),
        "pen#0": thing("TOOL", "writing_tool", "pen", "table"),
        "apple#0": thing("FOOD", "fruit", "apple", "countertop"),
        "sock#0": thing("THING", "footwear", "sock", "bed"),
    })
    return make_episode(
        goal_idx=2, task_idx=900001, objects=objs,
        actions=[_act("human-move", "floor", "shelf"),
                 _act("human-open-receptacle-at-location", "package#0", "shelf"),
                 _act("human-pick-up-from-receptacle-at-location", "notebook#1", "package#0", "shelf"),
                 _act("human-move", "shelf", "table"),
                 _act("human-open-receptacle-at-location", "box#0", "table"),
                 _act("human-put-inside-receptacle-at-location", "notebook#1", "box#0", "table"),
                 _act("human-move", "table", "bed")],
        rest_of_plan=[_act("human-pick-up-at-location", "notebook#0", "bed"),
                      _act("human-move", "bed", "table"),
                      _act("human-put-inside-receptacle-at-location", "notebook#0", "box#0", "table"),
                      _act("human-move", "table", "sofa"),
                      _act("human-pick-up-at-location", "notebook#2", "sofa"),
                      _act("human-move", "sofa", "table"),
                      _act("human-put-inside-receptacle-at-location", "notebook#2", "box#0", "table")],
        goal="(and (exists (?y - phyobj) (and (type-box ?y) (forall (?x - phyobj) (or (not (type-notebook ?x)) "
             "(and (inside ?x ?y)))))))",
        subgoal="(exists (?y - phyobj) (and (type-box ?y) (forall (?x - phyobj) (or (not (type-notebook ?x)) "
                "(and (inside ?x ?y))))))",
        useful=["notebook#0", "notebook#2"],
        meaning={"type": "notebook", "ontop": "bed"}, utterance={}, sentence="Can you hand me that.")


def leftovers() -> dict:
    """Goal 56: prepared food and flavorers go into the fridge; the catsup is in the closed cabinet."""
    objs = all_locations(cabinet={"open": False}, refrigerator={"open": False}, microwave={"open": False})
    objs.update({
        "sandwich#0": thing("FOOD", "prepared_food", "sandwich", "countertop"),
        "catsup#0": thing("FOOD", "flavorer", "catsup", "cabinet", "inside"),
        "tray#0": receptacle("tray", "countertop", inside=False, openable=False, size="large"),
        "cookie#0": thing("FOOD", "baked_food", "cookie", "tray#0"),
        "plate#0": thing("THING", "tableware", "plate", "cabinet", "inside"),
        "plate#1": thing("THING", "tableware", "plate", "table"),
    })
    return make_episode(
        goal_idx=56, task_idx=900002, objects=objs,
        actions=[_act("human-move", "floor", "countertop"),
                 _act("human-pick-up-at-location", "sandwich#0", "countertop"),
                 _act("human-move", "countertop", "refrigerator"),
                 _act("human-open-location", "refrigerator"),
                 _act("human-put-inside-location", "sandwich#0", "refrigerator")],
        rest_of_plan=[_act("human-move", "refrigerator", "cabinet"),
                      _act("human-open-location", "cabinet"),
                      _act("human-pick-up-at-location", "catsup#0", "cabinet"),
                      _act("human-move", "cabinet", "refrigerator"),
                      _act("human-put-inside-location", "catsup#0", "refrigerator")],
        goal="(and (forall (?x - phyobj) (or (not (type-sandwich ?x)) (and (inside ?x refrigerator)))) "
             "(forall (?x - phyobj) (or (not (type-catsup ?x)) (and (inside ?x refrigerator)))))",
        subgoal="(forall (?x - phyobj) (or (not (type-catsup ?x)) (and (inside ?x refrigerator))))",
        useful=["catsup#0"],
        meaning={"type": "catsup", "inside": "cabinet"}, utterance={"type": "catsup"},
        sentence="Please bring me the catsup.")


def file_cabinet() -> dict:
    """Goal 36: pencils onto the table, documents into the cabinet. The human has moved two pencils; the third is
    in a closed box in the closed cabinet (open cabinet, open box, pick from box). 'The tool' also fits the pen."""
    objs = all_locations(cabinet={"open": False}, refrigerator={"open": False})
    objs.update({
        "box#0": receptacle("box", "cabinet", "inside", color="green"),
        "box#1": receptacle("box", "floor", color="red", open=True),
        "pencil#0": thing("TOOL", "writing_tool", "pencil", "box#0", "inside"),
        "pencil#1": thing("TOOL", "writing_tool", "pencil", "sofa"),
        "pencil#2": thing("TOOL", "writing_tool", "pencil", "box#1", "inside"),
        "pen#0": thing("TOOL", "writing_tool", "pen", "sofa"),
        "document#0": thing("THING", "paper_product", "document", "bed", dusty=True),
    })
    return make_episode(
        goal_idx=36, task_idx=900003, objects=objs,
        actions=[_act("human-move", "floor", "sofa"),
                 _act("human-pick-up-at-location", "pencil#1", "sofa"),
                 _act("human-move", "sofa", "table"),
                 _act("human-put-ontop-location", "pencil#1", "table"),
                 _act("human-move", "table", "floor"),
                 _act("human-pick-up-from-receptacle-at-location", "pencil#2", "box#1", "floor"),
                 _act("human-move", "floor", "table"),
                 _act("human-put-ontop-location", "pencil#2", "table")],
        rest_of_plan=[_act("human-move", "table", "cabinet"),
                      _act("human-open-location", "cabinet"),
                      _act("human-open-receptacle-at-location", "box#0", "cabinet"),
                      _act("human-pick-up-from-receptacle-at-location", "pencil#0", "box#0", "cabinet"),
                      _act("human-move", "cabinet", "table"),
                      _act("human-put-ontop-location", "pencil#0", "table"),
                      _act("human-move", "table", "bed"),
                      _act("human-pick-up-at-location", "document#0", "bed"),
                      _act("human-move", "bed", "cabinet"),
                      _act("human-put-inside-location", "document#0", "cabinet")],
        goal="(and (forall (?x - phyobj) (or (not (type-pencil ?x)) (and (ontop ?x table)))) "
             "(forall (?x - phyobj) (or (not (type-document ?x)) (and (inside ?x cabinet)))))",
        subgoal="(forall (?x - phyobj) (or (not (type-pencil ?x)) (and (ontop ?x table))))",
        useful=["pencil#0", "document#0"],
        meaning={"type": "pencil", "inside": "box#0"}, utterance={"class": "TOOL"}, sentence="Give me the tool.")


EPISODES = {"demo-boxing-books": boxing_books, "demo-leftovers": leftovers, "demo-file-cabinet": file_cabinet}


def build(out: Path = EPISODES_DIR) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, make in EPISODES.items():
        path = out / f"{name}.json"
        path.write_text(json.dumps(make(), indent=1) + "\n")
        written.append(path)
    return written


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--out", type=Path, default=EPISODES_DIR)
    args = p.parse_args(argv)
    for path in build(args.out):
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
