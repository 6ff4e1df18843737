"""Evaluation: run an agent over episodes, replay its actions in the simulator, score and summarise."""
from .loop import (EpisodeRecord, Outcome, collect_paths, evaluate_episode, format_table, run_eval, simulate,
                   summarize, write_predictions)
from .metrics import METRICS, metric

__all__ = ["run_eval", "evaluate_episode", "simulate", "summarize", "format_table", "write_predictions",
           "collect_paths", "EpisodeRecord", "Outcome", "metric", "METRICS"]
