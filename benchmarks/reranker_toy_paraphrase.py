"""Sanity check of the training machinery on the synthetic colour task (not the shipped model's data):
train with and without paraphrase augmentation, test on clean and on paraphrased held-out sentences.

    python3 benchmarks/reranker_toy_paraphrase.py [--n 600] [--epochs 4] [--seed 0]

Prints top-1 accuracy (chance is 1/6) and the training time. Needs torch==2.13.0.
"""
from __future__ import annotations

import argparse
import dataclasses
import random
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from symbolic_fiser.language.reranker.paraphrase import paraphrase  # noqa: E402
from symbolic_fiser.language.reranker.toy import colour_task  # noqa: E402
from symbolic_fiser.language.reranker.train import top1_accuracy, train  # noqa: E402


def paraphrased(examples, seed, k=1):
    out = []
    for i, e in enumerate(examples):
        for j in range(k):
            out.append(dataclasses.replace(e, sentence=paraphrase(e.sentence, random.Random(f"{seed}:{i}:{j}"))))
    return out


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=600)
    ap.add_argument("--epochs", type=int, default=4)
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args()
    tr = colour_task(a.n, seed=a.seed)
    te = colour_task(300, seed=a.seed + 1000)
    te_para = paraphrased(te, seed=a.seed + 2000)
    for name, data in (("clean only", tr), ("clean + 2 paraphrases", tr + paraphrased(tr, a.seed, k=2))):
        t = time.time()
        r = train(data, epochs=a.epochs, seed=a.seed, progress=False)
        rr = r.reranker()
        print(f"{name:24s} ({len(data)} examples, {time.time() - t:5.1f} s): top-1 clean "
              f"{top1_accuracy(te, rr.score):.3f}, paraphrased {top1_accuracy(te_para, rr.score):.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
