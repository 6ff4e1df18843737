"""The robot's belief over the hidden part of the scene (partially observable game, issue #19).

`SceneBelief.from_view(world_seen, seen, actions)`: P(a thing of type T rests at location L), P(a named thing
exists / rests at L), the count of each type, and complete worlds sampled from the conditioned scene model.
`partial_view(world, visited, opened)`: what the looks show of a world (measurement and tests only)."""
from .evidence import Evidence
from .model import SceneBelief, SceneModel, SceneModelError
from .view import partial_view

__all__ = ["Evidence", "SceneBelief", "SceneModel", "SceneModelError", "partial_view"]
