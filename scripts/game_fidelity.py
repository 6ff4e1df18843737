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
the human's sentence is masked (the benchmark words it anew at each reset). With --directed the actions are a
scripted game per episode about the rarer actions instead (heat, cool, soak before and after switching the
appliance on, cleaning with a tool before and after soaking it, slicing, hand-overs and taking back, a receptacle
moved with its contents), step limit 200. It prints one line per difference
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


def _n(name: str) -> str:
    return name.replace("#", " ")


def fetch(od: dict, obj: str) -> list[str]:
    """Actions that go and pick up `obj` (opening what is in the way)."""
    w = od[obj]
    rel = "inside" if "inside" in w else "ontop" if "ontop" in w else None
    if rel is None:
        return []
    c = w[rel]
    out = []
    if od[c]["class"] == "LOCATION":
        out += [f"move to {c}"] + ([f"open {c}"] if "openable" in od[c]["ability"] else [])
        return out + [f"pick up {_n(obj)}"]
    rec = c
    r = "inside" if "inside" in od[rec] else "ontop"
    loc = od[rec][r]
    if od[loc]["class"] != "LOCATION":
        return []
    out += [f"move to {loc}"] + ([f"open {loc}"] if "openable" in od[loc]["ability"] else [])
    out += [f"open {_n(rec)}"] if "openable" in od[rec]["ability"] else []
    return out + [f"pick up {_n(obj)} from {_n(rec)}"]


def directed(od: dict, rng: random.Random) -> list[str]:
    """A scripted game about the rarer actions, read from the scene (this is a test tool: it may read the file):
    heat, cool, soak (before and after switching on), cleaning with a tool before and after soaking it, slicing,
    several hand-overs and taking back, a receptacle moved with its contents, opening and closing places."""
    out: list[str] = []
    by = collections.defaultdict(list)
    for n, d in od.items():
        for rel in ("inside", "ontop"):
            if rel in d:
                by[d[rel]].append(n)
    for app in ("microwave", "oven", "stove", "refrigerator", "sink"):
        if app not in od:
            continue
        verb = {"refrigerator": "cool", "sink": "soak"}.get(app, "heat")
        need = {"cool": "freezable", "soak": "soakable", "heat": "cookable"}[verb]
        items = [x for x in by[app] if need in od[x]["ability"]]
        if not items:
            continue
        x = _n(rng.choice(items))
        out += [f"move to {app}", f"{verb} {x}", f"open {app}", f"toggle on {app}", f"{verb} {x}", "look",
                f"{verb} {x}", f"toggle off {app}", f"toggle on {app}", f"{verb} {x}", f"close {app}", "inventory"]
    tools = [t for t in ("rag#0", "dishtowel#0", "hand_towel#0", "scrub_brush#0", "vacuum#0", "broom#0") if t in od]
    if tools:
        t = rng.choice(tools)
        out += fetch(od, t)
        dusty = [x for x, d in od.items() if d["class"] != "LOCATION" and any(a == t.split("#")[0] + "-cleanable"
                                                                              for a in d["ability"])]
        if dusty:
            x = rng.choice(dusty)
            w = od[x].get("inside", od[x].get("ontop"))
            if w and od[w]["class"] == "LOCATION":
                out += [f"move to {w}", f"open {w}", f"clean {_n(x)} with {_n(t)}", f"clean {w} with {_n(t)}"]
        out += ["move to sink", "toggle on sink", f"put {_n(t)} into sink", f"soak {_n(t)}", f"pick up {_n(t)}",
                "inventory"]
        if dusty:
            w = od[x].get("inside", od[x].get("ontop"))
            if w and od[w]["class"] == "LOCATION":
                out += [f"move to {w}", f"clean {_n(x)} with {_n(t)}", "look", f"clean {w} with {_n(t)}",
                        f"clean {_n(x)} with {_n(t)}"]
        out += ["move to floor", f"put {_n(t)} onto floor"]
    knives = [k for k in od if od[k]["type"] == "knife"]
    if knives:
        k = rng.choice(knives)
        out += fetch(od, k)
        sl = [x for x, d in od.items() if "sliceable" in d["ability"] and "ontop" in d
              and od[d["ontop"]]["class"] == "LOCATION"]
        if sl:
            x = rng.choice(sl)
            out += [f"move to {od[x]['ontop']}", f"slice {_n(x)} with {_n(k)}", f"slice {_n(x)} with {_n(k)}", "look"]
        out += ["move to human", f"give {_n(k)} to human"]
    recs = [r for r in od if od[r]["class"] == "RECEPTACLE" and by[r] and "ontop" in od[r]]
    if recs:
        r = rng.choice(recs)
        out += fetch(od, r) + ["inventory", "move to table", f"put {_n(r)} onto table", "look", "move to human",
                               f"take {_n(knives[0]) if knives else 'x'} from human", "move to table",
                               f"put {_n(knives[0]) if knives else 'x'} into {_n(r)}", f"open {_n(r)}",
                               f"put {_n(knives[0]) if knives else 'x'} into {_n(r)}", "look", f"close {_n(r)}",
                               "look", f"pick up {_n(r)}", "move to human", f"give {_n(r)} to human", "look"]
    return out


def random_choice(rng: random.Random, valid: list[str], names, name_set, questions) -> tuple[str, str]:
    r = rng.random()
    rare = [a for a in valid if a.split()[0] in RARE]
    if r < 0.55 and valid != ["wait", "yes", "no"]:
        # favour the rarer verbs (toggle, heat, cool, soak, slice, clean, put, give, take, open) when offered
        return rng.choice(rare if rare and rng.random() < 0.5 else valid), "valid"
    if r < 0.85:
        return random_action(rng, names, near_names(valid, name_set)), "built"
    if r < 0.99:
        return rng.choice(EXTRA + questions), "other"
    return "stop", "other"


def result_kind(ob: str) -> str:
    """What kind of answer a step got: the verb of a result that applied ("You heat"), or the refusal."""
    if ob.startswith("You ") and not ob.startswith(("You are not able", "You are at", "You are in front",
                                                   "You are holding")):
        kind = " ".join(ob.split()[:2])
        return kind + (" +goal" if ob.endswith("You reach the goal!") else "")
    for fixed in ("You are not able to do so.", "I cannot understand.", "I can't understand what you mean!"):
        if ob == fixed:
            return fixed
    if ob.startswith(("You are at", "You are in front")):
        return "(a look)"
    return "(other text)"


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
    ap.add_argument("--directed", action="store_true",
                    help="scripted games about the rarer actions (heat, cool, soak, clean, slice, hand-overs) "
                         "instead of random ones, with a step limit of 200")
    args = ap.parse_args(argv)
    rng = random.Random(args.seed)
    files = sorted(glob.glob(args.folder.rstrip("/") + "/*.json"))
    sample = rng.sample(files, min(args.episodes, len(files)))
    questions = list(QUESTIONS) + ["question: do you want a open one", "QUESTION: which type do you mean"]
    tried = same = steps = 0
    kinds = collections.Counter()
    results = collections.Counter()
    t0 = time.time()
    for f in sample:
        od = json.load(open(f))["current_object_dict"]
        names = list(od)
        name_set = set(names)
        for fully in (True, False):
            with contextlib.redirect_stdout(io.StringIO()):
                limit = 200 if args.directed else args.steps
                ref = HMTJerichoEnv(f, None, fully, step_limit=limit, get_valid=True)
                rob, rinfo = ref.reset()
            ours = GameEnv(f, fully=fully, step_limit=limit)
            oob, oinfo = ours.reset()
            tried += 1
            a_ = snapshot(rob, 0, False, rinfo)
            b_ = snapshot(oob, 0, False, oinfo)
            diff = "" if a_ == b_ else "reset: " + first_difference(a_, b_)
            history = []
            script = directed(od, random.Random(rng.random())) if args.directed else None
            while not diff:
                if script is not None:
                    if not script:
                        break
                    action, kind = script.pop(0), "directed"
                else:
                    action, kind = random_choice(rng, rinfo["valid"], names, name_set, questions)
                history.append(action)
                with contextlib.redirect_stdout(io.StringIO()):
                    r1 = ref.step(action)
                r2 = ours.step(action)
                steps += 1
                kinds[kind] += 1
                results[result_kind(r1[0])] += 1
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
    print("results seen:", ", ".join(f"{k} {n}" for k, n in sorted(results.items(), key=lambda kv: -kv[1])))
    return 0 if same == tried else 1


if __name__ == "__main__":
    sys.exit(main())
