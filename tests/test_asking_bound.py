"""benchmarks/asking_bound.py: the ceiling of what asking could add to a game run, on hand-made runs."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))

import asking_bound  # noqa: E402


def test_wrong_handover_steps_count_each_failed_fetch_and_the_move_away():
    run = ["move to sofa", "pick up cup 0", "move to human", "give cup 0 to human",
           "move to bed", "open drawer", "pick up cup 1", "move to human", "give cup 1 to human"]
    assert asking_bound.wrong_handover_steps(run, success=True) == 3 + 1
    assert asking_bound.wrong_handover_steps(run, success=False) == (3 + 1) + (3 + 1)
    assert asking_bound.wrong_handover_steps(run[:4], success=True) == 0


def test_the_ceiling_charges_the_first_question():
    # the shortest hand-over takes 4 steps: asking first scores at most 100 - 10 - 4 = 86
    assert asking_bound.ceiling(96.0, 4, asked=False, cost=10) == 0.0
    assert asking_bound.ceiling(80.0, 4, asked=False, cost=10) == 6.0
    assert asking_bound.ceiling(-40.0, 4, asked=False, cost=10) == 126.0
    # a run that asked already paid for its questions: the bound is the shortest hand-over's score
    assert asking_bound.ceiling(80.0, 4, asked=True, cost=10) == 16.0
    assert asking_bound.ceiling(80.0, None, asked=False, cost=10) == 0.0
