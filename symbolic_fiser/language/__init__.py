"""Language: the sentence parser, literal semantics A(u), the meaning space and the RSA listener/speaker.

    sentence ──parse_task / read_task──▶ Reading(kind, description: Utterance, argument)
    sentence ──parse_sentence──▶ Utterance ──literal_objects──▶ A(u)
    world + rewards per goal ──MeaningSpace / meaning_prior──▶ P(m | g) ──rsa──▶ listen() ▶ ListenerResult
"""
from .listener import ListenerResult, listen, listen_observation, mixture_from_posterior
from .meanings import MeaningSpace, WorldFeatures, meaning_prior, meaning_priors, mixture_prior, prior_pairs
from .parser import SentenceError, parse_sentence, parse_task, resolve, resolve_reading
from .reading import TaskRead, read_task, task_readings
from .rsa import (Pragmatics, RSATables, UtteranceSet, rsa_listener, rsa_speaker, rsa_tables, sample_meaning,
                  speaker)
from .semantics import literal_objects, satisfies
from .speaking import Spoken, hardness_level, speak
from .surface import surface_text
from .task import Reading, TaskError
from .utterance import CLEAN, Taxonomy, Utterance, UtteranceError

__all__ = [
    "Reading", "TaskError", "TaskRead", "parse_task", "read_task",
    "resolve_reading", "task_readings",
    "CLEAN", "ListenerResult", "MeaningSpace", "Pragmatics", "RSATables", "SentenceError", "Spoken", "Taxonomy",
    "Utterance", "UtteranceError", "UtteranceSet", "WorldFeatures", "hardness_level", "listen",
    "listen_observation", "literal_objects", "meaning_prior", "meaning_priors", "mixture_from_posterior",
    "mixture_prior", "parse_sentence", "prior_pairs", "resolve", "rsa_listener", "rsa_speaker", "rsa_tables",
    "sample_meaning", "satisfies", "speak", "speaker", "surface_text",
]
