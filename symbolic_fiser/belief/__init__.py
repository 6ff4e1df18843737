"""The robot's belief over the hidden part of the scene (partially observable game, issue #19).

`SceneBelief.from_view(world_seen, seen, actions)`: P(a thing of type T rests at location L), P(a named thing
exists / rests at L), the count of each type, and complete worlds sampled from the conditioned scene model.
`partial_view(world, visited, opened)`: what the looks show of a world (measurement and tests only)."""
from .evidence import Evidence
from .model import SceneBelief, SceneModel, SceneModelError
from .view import partial_view

__all__ = ["Evidence", "SceneBelief", "SceneModel", "SceneModelError", "partial_view", "listen_over_belief",
           "BeliefListening"]


def __getattr__(name):  # the listener pulls in plan recognition and language: imported on first use
    if name in ("listen_over_belief", "BeliefListening"):
        from . import listener
        return getattr(listener, name)
    raise AttributeError(name)
