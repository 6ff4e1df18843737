"""The benchmark's text game (spec section 9): the environment (`GameEnv`), questions and their answers, the
robot's reading of the texts (`TextReader`) and the loop that plays an agent (`play`). Light imports only (no
gymnasium: see `gym_env`)."""
from .answers import QUESTIONS, answer, is_question
from .env import GameEnv
from .play import Dialogue, Move, OneShotPlayer, Turn, play
from .reader import TextError, TextReader

__all__ = ["GameEnv", "QUESTIONS", "answer", "is_question", "play", "Dialogue", "Turn", "Move", "OneShotPlayer",
           "TextReader", "TextError"]
