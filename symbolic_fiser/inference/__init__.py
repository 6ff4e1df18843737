"""Plan recognition: P(goal | the human's actions), the remaining sub-goal's QSVO, P(useful) per object."""
from .likelihood import ModelConfig, Trajectory
from .pair_rewards import PairRewards, pair_rewards
from .posterior import GoalPosterior, Step, infer_goals, template_log_prior

__all__ = ["infer_goals", "GoalPosterior", "Step", "ModelConfig", "Trajectory", "template_log_prior",
           "PairRewards", "pair_rewards"]
