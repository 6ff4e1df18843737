"""symbolic-fiser: a robot that infers what the human is trying to do before following a vague instruction."""
from .episode import EpisodeError, GroundTruth, Observation, load_episode
from .world import Obj, World
from .inference import infer_goals

__all__ = ["load_episode", "infer_goals", "Observation", "GroundTruth", "EpisodeError", "World", "Obj"]
__version__ = "0.1.0"
