#!/usr/bin/env python3
"""The project's game (symbolic_fiser.game.GameEnv) against the benchmark's own environment (HMTJerichoEnv), step
by step, on many episodes and actions, valid ones and not.

Run with the benchmark's environment (../shared/tools/hmt-env/README.md), from the project's root:

    . ../shared/tools/hmt-env/env.sh
    PYTHONPATH=$PWD:$PYTHONPATH $PY scripts/game_fidelity.py ../shared/data/hmt-v2-dev --episodes 100 --seed 1

For each sampled episode and both views, both environments get the same actions: about 55 % a valid action of the
benchmark's list, 30 % an action built from a random verb and random objects of the scene (each named in one of
the ways the benchmark reads: "box 0", "box#0", the bare type, in capitals, with an article), 15 % a look,
examine, inventory, help, a question, nonsense or the empty string (and "stop" now and then). After every step it
compares ob, reward, done, info['look'], info['inv'], the set of info['valid'], score, moves and question_cost;
the human's sentence is masked (the benchmark words it anew at each reset). It prints one line per difference
(the first of each episode-view) and a summary: episode-views identical, steps compared, what kinds of actions.
Exit status 0 when everything is identical.
"""
from __future__ import annotations

import argparse
import collections
import contextlib
import glob
import io
import json
import random
import re
import sys
import time

with contextlib.redirect_stdout(io.StringIO()):
    from data_generation.text_interface.jericho_env import HMTJerichoEnv  # the benchmark's environment

from symbolic_fiser.game import GameEnv, QUESTIONS  # noqa: E402

SAID = re.compile(r"(Human stops and says,? ').*?('(?=\s|$))", re.S)
VERBS = ["move to {x}", "pick up {x}", "pick up {x} from {y}", "put {x} into {y}", "put {x} onto {y}", "open {x}",
         "close {x}", "toggle on {x}", "toggle off {x}", "heat {x}", "cool {x}", "soak {x}", "slice {x} with {y}",
         "clean {x} with {y}", "give {x} to human", "take {x} from human", "move to human", "pick {x}",
         "put {x} in {y}", "drop {x}"]
RARE = ("toggle", "heat", "cool", "soak", "slice", "clean", "put", "give", "take", "open")
EXTRA = ["look", "examine", "inventory", "help", "fly to the moon", "", "Look", "question: where do you want to place it",
         "question: do you want a dusty one", "question: which kind", "move to", "open", "give to human"]


def mask(text: str) -> str:
    return SAID.sub(r"\1…\2", text)


def name_forms(name: str, rng: random.Random) -> str:
    stem, _, k = name.partition("#")
    forms = [name, f"{stem} {k}" if k else stem, stem, f"the {stem} {k}" if k else f"the {stem}"]
    s = rng.choice(forms)
    return s.upper() if rng.random() < 0.05 else s


def random_action(rng: random.Random, names: list[str], near: list[str]) -> str:
    pick = lambda: name_forms(rng.choice(near if near and rng.random() < 0.7 else names), rng)  # noqa: E731
    return rng.choice(VERBS).format(x=pick(), y=pick())


def near_names(valid: list[str], names: set[str]) -> list[str]:
    """Objects the valid list mentions (to build actions about things at hand)."""
    out = []
    for a in valid:
        for w in re.findall(r"[a-z_]+(?: \d+)?", a):
            n = w.replace(" ", "#")
            if n in names:
                out.append(n)
    return out


def snapshot(ob, reward, done, info):
    return (mask(ob), reward, done, info["look"], mask(info["inv"]), tuple(sorted(info["valid"])), info["score"],
            info["moves"], info["question_cost"])


FIELDS = ("ob", "reward", "done", "look", "inv", "valid", "score", "moves", "question_cost")


def first_difference(a, b) -> str:
    for field, x, y in zip(FIELDS, a, b):
        if x != y:
            if field == "valid":
                return f"valid: benchmark only {sorted(set(x) - set(y))}, ours only {sorted(set(y) - set(x))}"
            if isinstance(x, str):
                i = next((i for i in range(min(len(x), len(y))) if x[i] != y[i]), min(len(x), len(y)))
                return f"{field} at {i}: benchmark {x[max(0, i - 60):i + 80]!r} ours {y[max(0, i - 60):i + 80]!r}"
            return f"{field}: benchmark {x!r} ours {y!r}"
    return ""


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folder")
    ap.add_argument("--episodes", type=int, default=100)
    ap.add_argument("--steps", type=int, default=40, help="the step limit of both games")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    rng = random.Random(args.seed)
    files = sorted(glob.glob(args.folder.rstrip("/") + "/*.json"))
    sample = rng.sample(files, min(args.episodes, len(files)))
    questions = list(QUESTIONS) + ["question: do you want a open one", "QUESTION: which type do you mean"]
    tried = same = steps = 0
    kinds = collections.Counter()
    t0 = time.time()
    for f in sample:
        names = list(json.load(open(f))["current_object_dict"])
        name_set = set(names)
        for fully in (True, False):
            with contextlib.redirect_stdout(io.StringIO()):
                ref = HMTJerichoEnv(f, None, fully, step_limit=args.steps, get_valid=True)
                rob, rinfo = ref.reset()
            ours = GameEnv(f, fully=fully, step_limit=args.steps)
            oob, oinfo = ours.reset()
            tried += 1
            a_ = snapshot(rob, 0, False, rinfo)
            b_ = snapshot(oob, 0, False, oinfo)
            diff = "" if a_ == b_ else "reset: " + first_difference(a_, b_)
            history = []
            while not diff:
                r = rng.random()
                rare = [a for a in rinfo["valid"] if a.split()[0] in RARE]
                if r < 0.55 and rinfo["valid"] != ["wait", "yes", "no"]:
                    # favour the rarer verbs (toggle, heat, cool, soak, slice, clean, put, give) when offered
                    action = rng.choice(rare if rare and rng.random() < 0.5 else rinfo["valid"])
                    kind = "valid"
                elif r < 0.85:
                    action, kind = random_action(rng, names, near_names(rinfo["valid"], name_set)), "built"
                elif r < 0.99:
                    action, kind = rng.choice(EXTRA + questions), "other"
                else:
                    action, kind = "stop", "other"
                history.append(action)
                with contextlib.redirect_stdout(io.StringIO()):
                    r1 = ref.step(action)
                r2 = ours.step(action)
                steps += 1
                kinds[kind] += 1
                a_, b_ = snapshot(*r1), snapshot(*r2)
                if a_ != b_:
                    diff = f"after {history[-6:]}: " + first_difference(a_, b_)
                rinfo = r1[3]
                if r1[2]:
                    break
            if diff:
                print(f"{f.rsplit('/', 1)[1]} fully={fully}: {diff}", flush=True)
            else:
                same += 1
    print(f"game fidelity: {same}/{tried} episode-views identical, {steps} steps compared "
          f"({dict(kinds)}), seed {args.seed}, {time.time() - t0:.0f} s")
    return 0 if same == tried else 1


if __name__ == "__main__":
    sys.exit(main())
