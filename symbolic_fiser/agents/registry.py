"""The agent registry.

An agent is any object with ``.name``, ``.privileged`` and ``act(observation, truth=None) -> Decision``. Register a
class or factory with ``@register("name", privileged=False, description="...")``; ``get(name)`` builds one.
Privileged agents (e.g. ``oracle``) are given the episode's `GroundTruth`; every other agent gets ``truth=None``.
Every module of the ``symbolic_fiser.agents`` package is imported the first time the registry is queried, so an
agent module only has to exist to be found.
"""
from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass, field
from typing import Any, Callable

#: The agent `run`, `demo` and `explain` use unless told otherwise: the product's default.
DEFAULT_AGENT = "fiser"
#: The agent `eval --game` and `play` use unless told otherwise: the asking robot (agents/ask.py).
DEFAULT_GAME_AGENT = "fiser-ask"


@dataclass
class Decision:
    """What an agent chose: the robot's action texts, the object it means to act on, the task's argument (None
    for a hand-over, the destination of a move_to, the verb of a change_state), and JSON-able details."""

    actions: list[str]
    target: str | None
    info: dict[str, Any] = field(default_factory=dict)
    argument: str | None = None

    def to_dict(self) -> dict:
        return {"actions": list(self.actions), "target": self.target, "argument": self.argument,
                "info": self.info}


@dataclass(frozen=True)
class AgentEntry:
    name: str
    factory: Callable[..., Any]
    privileged: bool
    description: str


_REGISTRY: dict[str, AgentEntry] = {}
_loaded = False


def register(name: str, privileged: bool = False, description: str = ""):
    """Class/factory decorator. The built agent gets ``.name`` and ``.privileged`` if it does not set them."""

    def deco(factory):
        if name in _REGISTRY and _REGISTRY[name].factory is not factory:
            raise ValueError(f"agent {name!r} is already registered")
        doc = description or (factory.__doc__ or "").strip().split("\n")[0]
        _REGISTRY[name] = AgentEntry(name, factory, privileged, doc)
        return factory

    return deco


def _load_all() -> None:
    global _loaded
    if _loaded:
        return
    _loaded = True
    from .. import agents
    for info in sorted(pkgutil.iter_modules(agents.__path__), key=lambda m: m.name):
        if info.name != "registry":
            importlib.import_module(f"{agents.__name__}.{info.name}")


def entry(name: str) -> AgentEntry:
    _load_all()
    try:
        return _REGISTRY[name]
    except KeyError:
        raise KeyError(f"unknown agent {name!r}; known agents: {', '.join(names())}") from None


def get(name: str, goal_space: str | None = None, **kwargs):
    """A new agent instance of the registered `name`. `goal_space` ("full", "v2"): the goal templates the agent
    recognises plans in, for the agents that recognise plans (the others have no use for it)."""
    e = entry(name)
    if goal_space is not None and _takes(e.factory, "goal_space"):
        kwargs["goal_space"] = goal_space
    agent = e.factory(**kwargs)
    if getattr(agent, "name", None) is None:
        agent.name = e.name
    if getattr(agent, "privileged", None) is None:
        agent.privileged = e.privileged
    return agent


def _takes(factory, param: str) -> bool:
    import inspect
    try:
        params = inspect.signature(factory).parameters
    except (TypeError, ValueError):
        return False
    return param in params or any(p.kind is p.VAR_KEYWORD for p in params.values())


def names() -> list[str]:
    _load_all()
    return sorted(_REGISTRY)


def listing() -> list[str]:
    """One line per agent, privileged ones marked."""
    _load_all()
    return [f"{e.name}{' [privileged: reads ground truth]' if e.privileged else ''}: {e.description}"
            for e in sorted(_REGISTRY.values(), key=lambda e: e.name)]
