"""How much asking could add at most to a game run: the ceiling of any question strategy over the agent's score.

    python3 benchmarks/asking_bound.py RESULTS.jsonl EPISODES [--cost 10]

RESULTS.jsonl: the predictions file of an `eval --game` run (partially or fully observable); EPISODES: the folder
its episodes are in. Per episode the script reads the truth (the objects of the human's meaning, A(m)) and the
shortest hand-over of any of them from the robot's start in the whole world (the fully observable plan,
`planning.plan_lengths`: move, open what is closed, pick up, move to the human, give). A robot that asks is
charged at least `--cost` for its first question (10: every question but "can you say it clearly", which costs
30), and at best then walks that shortest hand-over: its score is at most 100 − cost − shortest. So an episode in
which the agent, without asking, scored s gains from asking at most

    ceiling = max(0, 100 − cost − shortest − s)   (an agent that asked in the run: max(0, 100 − shortest − s))

an optimistic bound: one question never tells the robot both which object is meant and where an unseen one
lies. Printed per level: episodes, the agent's mean score, the mean ceiling, the episodes with a ceiling above
0, and (for what the ceiling is made of) the mean steps the agent spent on hand-overs that did not end the game
(each from its pick-up to its give, plus the move away). The script reads the truth to score; the agent never
saw it.
"""
from __future__ import annotations

import argparse
import json
import sys
from collections import defaultdict
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from symbolic_fiser.actions.robot import ROBOT_START  # noqa: E402
from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.planning.bfs import plan_lengths  # noqa: E402

REWARD = 100.0


def wrong_handover_steps(actions: list[str], success: bool) -> int:
    """Steps spent on hand-overs that did not end the game: each from its pick-up to its give, plus one move."""
    gives = [i for i, a in enumerate(actions) if a.startswith("give ")]
    wrong = gives[:-1] if success else gives
    total = 0
    for i in wrong:
        j = i
        while j > 0 and not actions[j].startswith("pick up "):
            j -= 1
        total += i - j + 2
    return total


def ceiling(score: float, shortest: float | None, asked: bool, cost: float) -> float:
    """The most asking could add to `score` (see the module's note); 0 when nothing meant can be handed over."""
    if shortest is None:
        return 0.0
    best = REWARD - shortest - (0.0 if asked else cost)
    return max(0.0, best - score)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("results", type=Path)
    ap.add_argument("episodes", type=Path)
    ap.add_argument("--cost", type=float, default=10.0, help="the cheapest question's cost (10)")
    args = ap.parse_args(argv)
    rows = defaultdict(list)
    for line in args.results.open():
        r = json.loads(line)
        if "metrics" not in r or not r["metrics"]:
            continue
        ep = load_episode(args.episodes / r["episode"])
        world = ep.observation.world
        meant = [n for n in ep.truth.meant if n in world]
        lengths = plan_lengths(world, meant, ROBOT_START) if meant else {}
        shortest = min(lengths.values()) if lengths else None
        m = r["metrics"]
        asked = m.get("questions", 0) > 0
        rows[r.get("level")].append((m["score"], ceiling(m["score"], shortest, asked, args.cost),
                                     wrong_handover_steps(r["actions"], bool(m["success"]))))
    print(f"{args.results}: ceiling of asking (first question costs {args.cost:g})")
    print("level     n   score  ceiling  ceiling>0  wrong-handover steps")
    allrows = []
    for level in sorted(rows, key=lambda x: (x is None, x)):
        v = rows[level]
        allrows += v
        print(f"{level!s:>5} {len(v):5d} {sum(x[0] for x in v) / len(v):7.2f} {sum(x[1] for x in v) / len(v):8.2f}"
              f" {sum(1 for x in v if x[1] > 0):10d} {sum(x[2] for x in v) / len(v):21.2f}")
    v = allrows
    print(f"{'all':>5} {len(v):5d} {sum(x[0] for x in v) / len(v):7.2f} {sum(x[1] for x in v) / len(v):8.2f}"
          f" {sum(1 for x in v if x[1] > 0):10d} {sum(x[2] for x in v) / len(v):21.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
