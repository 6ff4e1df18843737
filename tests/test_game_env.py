"""The game environment (symbolic_fiser.game.GameEnv): the benchmark's texts, rewards and end conditions.

The dev replay is the reference check: every dev episode's expert actions, both views, give exactly the file's
`demo_observations_*` strings (the benchmark's own texts). The other tests use a small hand-made episode (no shared
data); their expected texts follow the benchmark's code and were compared with its environment by
scripts/game_fidelity.py."""
import json

import pytest

from symbolic_fiser.game import GameEnv, answer
from symbolic_fiser.game.answers import CLEARLY, TYPE, WHERE, state_question

from conftest import dev_files, full_dev_files, needs_dev, needs_full_dev

ONTOP = ["has-ontop", "dustyable", "stainable"]
TASK = ("\nThe human agent has taken a list of actions towards a goal, which includes:\n"
        "Human moves to the table.\nHuman stops and says, 'Give me the book.'\n")


def small_episode(**meaning):
    objects = {
        "floor": {"class": "LOCATION", "subclass": "ontop", "type": "floor", "ability": ONTOP,
                  "states": {"dusty": False, "stained": True}},
        "table": {"class": "LOCATION", "subclass": "ontop", "type": "table", "ability": ONTOP,
                  "states": {"dusty": True, "stained": False}},
        "cabinet": {"class": "LOCATION", "subclass": "inside", "type": "cabinet",
                    "ability": ["has-inside", "openable", "dustyable"], "states": {"open": False, "dusty": True}},
        "oven": {"class": "LOCATION", "subclass": "inside", "type": "oven",
                 "ability": ["has-inside", "openable", "toggleable"], "states": {"open": False, "toggled": True}},
        "box#0": {"class": "RECEPTACLE", "subclass": "box", "type": "box",
                  "ability": ["has-inside", "openable", "dustyable"], "ontop": "table",
                  "states": {"color": "red", "size": "large", "open": False, "dusty": False}},
        "box#1": {"class": "RECEPTACLE", "subclass": "box", "type": "box",
                  "ability": ["has-inside", "openable"], "ontop": "table", "states": {"open": False}},
        "tray#0": {"class": "RECEPTACLE", "subclass": "tray", "type": "tray", "ability": ["has-ontop"],
                   "inside": "cabinet", "states": {"size": "small"}},
        "book#0": {"class": "THING", "subclass": "paper_product", "type": "book", "ability": ["dustyable"],
                   "inside": "box#0", "states": {"dusty": True}},
        "book#1": {"class": "THING", "subclass": "paper_product", "type": "book", "ability": [],
                   "ontop": "table", "states": {}},
        "apple#0": {"class": "FOOD", "subclass": "fruit", "type": "apple", "ability": ["cookable"],
                    "inside": "oven", "states": {"cooked": False}},
        "pear#0": {"class": "FOOD", "subclass": "fruit", "type": "pear", "ability": ["cookable"],
                   "ontop": "tray#0", "states": {}},
        "lamp#0": {"class": "TOOL", "subclass": "illumination_tool", "type": "lamp", "ability": ["toggleable"],
                   "ontop": "floor", "states": {"toggled": False}},
    }
    return {
        "current_object_dict": objects, "initial_object_dict": objects,
        "action_list": [{"name": "human-move", "arguments": ["h", "floor", "table"]}],
        "task_description": TASK,
        "_meaning": ["bring_me", meaning or {"type": "book", "inside": "box#0"}, None],
        "_objects_in_meaning": [["book#0", None]],
        "demo_actions": [], "level": 1,
    }


def make(fully=True, step_limit=40, **meaning):
    return GameEnv(None, fully=fully, step_limit=step_limit, raw=small_episode(**meaning))


# -- the reference: the files' own texts ------------------------------------------------------------------------
def _replay_mismatches(files):
    """Every file, both views: the transcript before each expert step is the file's string; the last step reaches
    the goal (+100, "You reach the goal!") and the score is 100 - steps. Returns the first mismatch per file."""
    wrong = []
    for f in files:
        raw = json.loads(f.read_bytes())
        full = GameEnv(f, fully=True, raw=raw)
        for env, key in ((full, "demo_observations_fully"), (full.view(False), "demo_observations_partially")):
            env.reset()
            expected = raw[key]
            actions = raw["demo_actions"]
            assert len(expected) == len(actions)
            for i, a in enumerate(actions):
                if env.transcript() != expected[i]:
                    wrong.append((f.name, key, i))
                    break
                ob, reward, done, info = env.step(a)
                assert done == (i == len(actions) - 1), (f.name, a, ob)
            else:
                assert reward == 99 and ob.endswith("You reach the goal!"), (f.name, ob)
                assert info["score"] == 100 - len(actions) and info["moves"] == len(actions)
                assert info["look"] == "unknown" and info["valid"] == ["wait", "yes", "no"]
    return wrong


@needs_dev
def test_demo_replay_gives_the_files_strings_on_every_dev_episode():
    wrong = _replay_mismatches(dev_files())
    assert not wrong, f"{len(wrong)} transcripts differ, first {wrong[:3]}"


@needs_full_dev
def test_demo_replay_gives_the_files_strings_on_every_full_dev_episode():
    """The whole benchmark's dev (bring_me, move_to, change_state: heat, cool, soak, slice, toggle, clean...):
    the expert's actions give each file's demo_observations_fully and demo_observations_partially exactly."""
    files = full_dev_files()
    kinds = {json.loads(f.read_bytes())["_meaning"][0] for f in files}
    assert kinds == {"bring_me", "move_to", "change_state"}
    wrong = _replay_mismatches(files)
    assert not wrong, f"{len(wrong)} transcripts differ, first {wrong[:3]}"


# -- the contract -----------------------------------------------------------------------------------------------
def test_reset_opening_look_inventory_and_info_keys():
    env = make()
    ob, info = env.reset()
    assert set(info) == {"look", "inv", "valid", "score", "moves", "question_cost"}
    assert ob.startswith("Welcome to the world! In the room there is the human a table a cabinet an oven. "
                         "The human agent has taken a list of actions towards a goal which includes: "
                         "Human moves to the table. Human stops and says 'Give me the book.' "
                         "Now you are standing on the floor. You are at the floor. You see stained floor. "
                         "On floor you can see toggled-off lamp 0. You see dusty table.")
    assert ob.endswith("Human is currently holding nothing. Now it is your turn to help human to achieve the goal!")
    # fully observable: the other places show everything, closed or not; commas gone, whitespace kept
    assert info["look"] == (
        "\nYou are at the floor.\n\nYou see stained floor.\nOn floor you can see  toggled-off lamp 0. "
        "\nYou see dusty table.\nOn table you can see  red large closed box 0  closed box 1  book 1. "
        "In box 0 you can see  dusty book 0. "
        "\nYou see closed dusty cabinet.\nIn cabinet you can see  small tray 0. On tray 0 you can see  pear 0. "
        "\nYou see closed toggled-on oven.\nIn oven you can see  apple 0. \nHuman is currently holding nothing.\n")
    assert info["inv"] == ("You are holding nothing.\nRecall your task:\n\nThe human agent has taken a list of "
                           "actions towards a goal which includes:\nHuman moves to the table.\n"
                           "Human stops and says 'Give me the book.'\n")
    assert (info["score"], info["moves"], info["question_cost"]) == (0, 0, 0)


def test_partial_view_and_the_quirk_at_the_robots_place():
    env = make(fully=False)
    _, info = env.reset()
    assert info["look"] == "\nYou are at the floor.\n\nYou see stained floor.\nOn floor you can see  toggled-off lamp 0. "
    ob, *_ = env.step("move to table")
    assert ob == "You move from the floor to the table."
    _, _, _, info = env.step("look")
    # a closed receptacle where the robot stands shows no contents, in both views
    assert "In box 0" not in info["look"]
    full = make(fully=True)
    full.reset()
    _, _, _, info = full.step("move to table")
    assert info["look"].startswith("\nYou are at the table.\n\nYou see dusty table.\nOn table you can see  red large "
                                   "closed box 0  closed box 1  book 1. \nYou see stained floor.")
    assert "In box 0" not in info["look"]
    ob, _, _, info = env.step("move to cabinet")
    assert info["look"] == "\nYou are at the cabinet.\n\nYou see closed dusty cabinet.\n"


def test_valid_actions_and_the_open_leak():
    env = make()
    env.reset()
    _, _, _, info = env.step("move to table")
    valid = set(info["valid"])
    assert {"move to human", "move to floor", "move to table", "move to cabinet", "move to oven",
            "pick up box 0", "pick up box 1", "pick up book 1", "open box 0"} == valid
    # "open box 1" is missing: box 1 is closed and empty (the list tells what the robot has not seen)
    env.step("pick up book 1")
    _, _, _, info = env.step("look")
    assert {"open box 0", "open box 1", "put book 1 onto table"} <= set(info["valid"])


def test_object_names_in_actions():
    for text in ("pick up book 1", "pick up book#1", "Pick up Book 1.", "pick up the book 1"):
        env = make()
        env.reset()
        env.step("move to table")
        ob, *_ = env.step(text)
        assert ob == "You pick up the book (book 1) from the table.", text
    env = make()
    env.reset()
    env.step("move to cabinet")
    env.step("open cabinet")
    ob, *_ = env.step("pick up pear from tray")  # unique types: the bare type
    assert ob == "You pick up the pear from the small tray at the cabinet."
    env = make()
    env.reset()
    env.step("move to table")
    assert env.step("pick up book")[0] == "I cannot understand."  # two books


def test_rewards_score_and_the_ends():
    env = make()
    env.reset()
    steps = [("look", 0, False), ("examine", 0, False), ("inventory", -1, False), ("help", -1, False),
             ("fly to the moon", -1, False), ("pick up table", -1, False)]
    score = 0
    for action, reward, done in steps:
        ob, r, d, info = env.step(action)
        score += r
        assert (r, d, info["score"]) == (reward, done, score), action
    assert env.step("fly to the moon")[0] == "I cannot understand."
    assert env.step("pick up table")[0] == "You are not able to do so."
    assert env.step("help")[0].startswith("The valid actions you can perform: move to [LOCATION];")
    ob, r, d, info = env.step("stop")
    assert (ob, r, d) == ("You stop the game.", -1, True)
    assert info["look"] == "unknown" and info["valid"] == ["wait", "yes", "no"] and info["moves"] == 10


def test_step_limit_ends_the_game():
    env = make(step_limit=3)
    env.reset()
    assert not env.step("look")[2] and not env.step("move to table")[2]
    ob, r, done, info = env.step("move to floor")
    assert done and r == -1 and info["moves"] == 3
    assert info["look"] != "unknown"  # the limit ends the game without blanking the info (as the benchmark)


def test_wrong_handover_goes_on_and_take_back():
    env = make()
    env.reset()
    for a in ("move to table", "pick up book 1", "move to human"):
        env.step(a)
    ob, r, done, info = env.step("give book 1 to human")
    assert (ob, r, done) == ("You give the book (book 1) to human.", -1, False)
    assert info["look"].startswith("\nYou are in front of the human who is currently holding the book (book 1).\n")
    assert "take book 1 from human" in info["valid"]
    ob, r, done, info = env.step("take book 1 from human")
    assert (ob, done) == ("You take the book (book 1) from human.", False)
    assert info["inv"].startswith("You are holding  book 1.\n")
    env.step("give book 1 to human")
    for a in ("move to table", "open box 0", "pick up book 0 from box 0", "move to human"):
        assert not env.step(a)[2], a
    ob, r, done, info = env.step("give book 0 to human")
    assert ob == "You give the book (book 0) to human. You reach the goal!" and r == 99 and done
    assert info["score"] == 100 - 11
    assert env.transcript().endswith(" [SEP] give book 0 to human [SEP] You give the book (book 0) to human.\n"
                                     "You reach the goal!\n")


def test_questions_cost_and_answer_from_the_meaning():
    env = make(type="book", inside="box#0")
    _, info0 = env.reset()
    ob, r, done, info = env.step(TYPE)
    assert (ob, r, done, info["question_cost"]) == ("I mean the book.", -10, False, 10)
    ob, r, _, info = env.step(WHERE)
    assert ob == "Inside the large red box (box 0)."
    ob, r, _, info = env.step(CLEARLY)
    assert (ob, r, info["question_cost"], info["score"]) == ("I mean the book in the large red box (box 0).", -30,
                                                             50, -50)
    assert env.step(state_question("dusty"))[0] == "I don't care."
    assert env.step("question: what is the meaning of life")[:2] == ("I cannot understand.", -10)
    assert env.step(TYPE)[0] == answer(TYPE, {"type": "book", "inside": "box#0"}, env._world)
    assert info["look"] == info0["look"]


def test_other_verbs_follow_the_benchmark():
    env = make()
    env.reset()
    assert env.step("toggle on lamp")[0] == "You toggle the lamp on."
    _, _, _, info = env.step("look")
    assert "toggled-on lamp 0" in info["look"]
    env.step("move to oven")
    # heating needs the robot's hands empty and the oven on; closed is fine
    assert "heat apple" in env.step("look")[3]["valid"]
    assert env.step("heat apple")[0] == "You heat the apple up with the oven."
    assert env.step("open oven")[0] == "You open the oven."
    _, _, _, info = env.step("look")
    # the object dictionary keeps the oven on (the valid list still offers heating) but the planning state has
    # it off: heating again is not possible
    assert "toggled-on oven" in info["look"] and "cooked apple 0" in info["look"] and "heat apple" in info["valid"]
    assert env.step("heat apple")[0] == "You are not able to do so."
    assert env.step("toggle off oven")[0] == "You are not able to do so."
    assert env.step("toggle on oven")[0] == "You toggle the oven on."


def test_other_tasks_goals():
    """The benchmark's goals of the other task kinds (its get_meaning_goal): move-to, the object in/on the target;
    a state task, the object has the state."""
    raw = small_episode()
    raw["_meaning"] = ["move_to", {"type": "book"}, "floor"]
    raw["_objects_in_meaning"] = [["book#1", None]]
    env = GameEnv(None, raw=raw)
    env.reset()
    for a in ("move to table", "pick up book 1", "move to floor"):
        assert not env.step(a)[2]
    ob, r, done, _ = env.step("put book 1 onto floor")
    assert done and r == 99 and ob.endswith("You reach the goal!")
    raw = small_episode()
    raw["_meaning"] = ["change_state", {"type": "apple"}, "heat"]
    raw["_objects_in_meaning"] = [["apple#0", None]]
    env = GameEnv(None, raw=raw)
    env.reset()
    assert not env.step("move to oven")[2]
    assert env.step("heat apple")[1:3] == (99, True)
    raw["_meaning"][2] = "fly"
    with pytest.raises(ValueError, match="_meaning"):
        GameEnv(None, raw=raw)


def test_views_share_the_episode_and_reset_starts_over():
    env = make(fully=True)
    assert "move to table" in env.valid_actions and env.transcript() == ""  # before the first reset
    ob, info = env.reset()
    env.step("move to table")
    env.step("pick up book 1")
    part = env.view(False)
    pob, pinfo = part.reset()
    assert pob != ob and pinfo["look"].startswith("\nYou are at the floor.") and "Human is" not in pinfo["look"]
    assert env.reset() == (ob, info)  # a reset forgets the game
    assert env.transcript() == env.transcript().split(" [SEP] ")[0]
