"""The benchmark's text game (spec section 9): the environment (`GameEnv`), questions and their answers; the
player loop joins here as it is built. Light imports only (no gymnasium: see `gym_env`)."""
from .answers import QUESTIONS, answer, is_question
from .env import GameEnv

__all__ = ["GameEnv", "QUESTIONS", "answer", "is_question"]
