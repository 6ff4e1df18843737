"""The benchmark's text game (spec section 9): questions and their answers; the environment and the player loop
join here as they are built."""
from .answers import QUESTIONS, answer, is_question

__all__ = ["QUESTIONS", "answer", "is_question"]
