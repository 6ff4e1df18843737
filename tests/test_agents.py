import pytest

from symbolic_fiser.agents import registry
from symbolic_fiser.agents.registry import Decision
from symbolic_fiser.demo import embedded_episodes
from symbolic_fiser.episode import load_episode


def test_registry_lists_and_builds_agents():
    assert {"random", "oracle"} <= set(registry.names())
    oracle = registry.get("oracle")
    assert oracle.name == "oracle" and oracle.privileged
    rnd = registry.get("random")
    assert rnd.name == "random" and not rnd.privileged
    listing = "\n".join(registry.listing())
    assert "oracle [privileged" in listing and "random [privileged" not in listing
    with pytest.raises(KeyError, match="unknown agent 'nobody'.*oracle"):
        registry.get("nobody")


def test_register_decorator_and_duplicate_names():
    @registry.register("test-constant", description="always nothing")
    class Constant:
        def act(self, observation, truth=None):
            return Decision([], None, {})

    try:
        a = registry.get("test-constant")
        assert a.name == "test-constant" and a.privileged is False
        assert "test-constant: always nothing" in registry.listing()
        with pytest.raises(ValueError, match="already registered"):
            registry.register("test-constant")(lambda: None)
    finally:
        registry._REGISTRY.pop("test-constant")


def test_oracle_hands_over_a_meant_object():
    ep = load_episode(embedded_episodes()[0])
    d = registry.get("oracle").act(ep.observation, ep.truth)
    assert d.target in ep.truth.meant and d.actions[-1].startswith("give ")
    with pytest.raises(ValueError, match="ground truth"):
        registry.get("oracle").act(ep.observation)


def test_random_is_reproducible_per_episode():
    eps = [load_episode(p) for p in embedded_episodes()]
    a, b = registry.get("random"), registry.get("random")
    for ep in eps:
        d1, d2 = a.act(ep.observation), b.act(ep.observation)
        assert d1 == d2
        assert ep.observation.world[d1.target].movable
        assert d1.actions[-1] == f"give {ep.observation.world.display_name(d1.target)} to human"
    # different episodes (ids) give different draws for at least one pair; a different seed changes it too
    targets = {registry.get("random", seed=s).act(eps[0].observation).target for s in range(10)}
    assert len(targets) > 1
