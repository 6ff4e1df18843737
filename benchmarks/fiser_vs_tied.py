"""Where fiser loses to tied-goal-oracle: the episodes of a level that fiser fails and the tied oracle solves,
and what plan recognition made of them (reads the truth: a diagnostic, never part of an agent).

    python3 benchmarks/fiser_vs_tied.py DIR FISER.jsonl TIED.jsonl [--level 3] [--limit 200]

FISER.jsonl / TIED.jsonl: `eval DIR --agent fiser|tied-goal-oracle --out ...`. Prints how much posterior mass the
true goal's tie class has (quantiles), how often fiser's top goal is the true goal's template (another filling),
and the mean tie-class size. Generated episodes only for any choice (never choose on ../shared).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from symbolic_fiser.agents.fiser import tied_goals, true_goal_index  # noqa: E402
from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.evaluation.paired import read_predictions  # noqa: E402
from symbolic_fiser.inference import infer_goals  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("fiser")
    ap.add_argument("tied")
    ap.add_argument("--level", type=int, default=3)
    ap.add_argument("--limit", type=int, default=200)
    a = ap.parse_args(argv)
    f, t = read_predictions(a.fiser, "success_at_demo"), read_predictions(a.tied, "success_at_demo")
    eps = sorted(e for e in set(f) & set(t) if f[e][0] == str(a.level) and not f[e][1] and t[e][1])
    print(f"level {a.level}: {len(eps)} episodes fiser fails and tied-goal-oracle solves; analysing "
          f"{min(len(eps), a.limit)}")
    mass, same, size = [], [], []
    for e in eps[:a.limit]:
        ep = load_episode(Path(a.dir) / e)
        post = infer_goals(ep.observation)
        i = true_goal_index(post, ep.truth)
        tie = tied_goals(post, i)
        top = int(np.argmax(post.probs))
        mass.append(float(post.probs[tie].sum()))
        same.append(post.goals[top].template_id == post.goals[i].template_id)
        size.append(len(tie))
    if not mass:
        return 0
    q = np.quantile(mass, [0.1, 0.25, 0.5, 0.75, 0.9])
    print("P(true goal's tie class), quantiles 10/25/50/75/90 %: " + " / ".join(f"{v:.3f}" for v in q))
    print(f"fiser's top goal has the true goal's template: {np.mean(same):.3f}; mean tie-class size "
          f"{np.mean(size):.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
