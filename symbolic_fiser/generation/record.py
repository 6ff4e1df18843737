"""An episode as the benchmark's files write it (HandMeThat v2 JSON): `episode_record` puts one attempt's pieces
into the file's fields, in the files' order, for every path of the generator (the v2 bring-me path,
`pipeline.attempt`; a kind with an argument on a v2 goal, `pipeline.attempt_kind`; any kind on any goal,
`general.attempt_general`)."""
from __future__ import annotations

from ..world import World, obj_to_dict
from .goals import subgoal_pddl
from .text import task_description


def _pairs(ps) -> list:
    return [[n, a] for n, a in ps]


def episode_record(goal_id: int, w0: World, cur: World, goal_pddl: str, done, solution, *, meaning: list,
                   utterance: list, rsa_meaning: list, in_utterance, meant, useful, in_rsa_meaning, level: int,
                   subgoal, demo: list[str], sentence: str) -> dict:
    """The episode file of one attempt. `done`: the human's actions until it stopped, `solution` its whole
    plan; `meaning`, `utterance`, `rsa_meaning`: ``[kind, {attribute: value}, argument]``; `in_utterance`,
    `meant`, `useful`, `in_rsa_meaning`: (object, argument) pairs; `subgoal`: the sub-goal the meant object
    serves. ``task_idx`` is None: the run sets it."""
    return {
        "goal_idx": goal_id,
        "task_idx": None,  # set by the caller
        "initial_object_dict": {o.name: obj_to_dict(o) for o in w0},
        "current_object_dict": {o.name: obj_to_dict(o) for o in cur},
        "_goal": goal_pddl,
        "action_list": [a.to_dict() for a in done],
        "_meaning": meaning,
        "utterance": utterance,
        "_possible_solution": [a.to_dict() for a in solution],
        "_objects_in_utterance": _pairs(in_utterance),
        "_objects_in_meaning": _pairs(meant),
        "_useful_objects": _pairs(useful),
        "level": level,
        "_rsa_meaning": rsa_meaning,
        "_objects_in_rsa_meaning": _pairs(in_rsa_meaning),
        "_subgoal": subgoal_pddl(subgoal),
        "demo_actions": demo,
        "demo_observations_partially": [],
        "demo_observations_fully": [],
        "task_description": task_description(done, sentence),
    }
