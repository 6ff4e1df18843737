"""The scene belief (symbolic_fiser/belief): exact against the generator's own scenes, a point mass when all is
seen, seen containers exact, the human's actions and ``type#k`` names read as evidence."""
import json

import numpy as np
import pytest

from symbolic_fiser.belief import SceneBelief, SceneModel, SceneModelError, partial_view
from symbolic_fiser.episode import episode_from_dict
from symbolic_fiser.generation.pipeline import Generator, generate_episode
from symbolic_fiser.generation.placement import DEFAULT_DOMAIN, load_placement
from symbolic_fiser.generation.scene import sample_scene
from symbolic_fiser.world import World

MODEL = SceneModel.load()
TYPES = tuple(t for _, _, ts in MODEL.subclasses for t in ts)
T_INDEX = {t: i for i, t in enumerate(TYPES)}
L_INDEX = {loc: i for i, loc in enumerate(MODEL.locations)}


def truth_table(world: World) -> np.ndarray:
    out = np.zeros((len(TYPES), len(MODEL.locations)), dtype=bool)
    for o in world:
        if o.is_location:
            continue
        r = world.location_of(o.name)
        if r is not None:
            out[T_INDEX[o.type], L_INDEX[r]] = True
    return out


@pytest.fixture(scope="module")
def scenes():
    rng = np.random.default_rng(20261)
    placement = load_placement()
    return [sample_scene(placement, rng) for _ in range(1200)]


def locations_only(world: World) -> World:
    return World({o.name: o for o in world if o.is_location}, human_at="floor")


def assert_matches(accepted, belief):
    """The belief's P(type at location) against the frequencies in scenes drawn from the generator and kept when
    they agree with the evidence: each pair within 4.5 standard errors, and per location the expected number of
    types present within 4 standard errors (a sum over ~140 types: a systematic error shows there)."""
    n = len(accepted)
    assert n >= 150
    truth = np.array([truth_table(w) for w in accepted], dtype=float)
    emp = truth.mean(axis=0)
    _, tab = belief.type_table()
    sd = np.sqrt(np.maximum(tab * (1 - tab), 1.0 / n) / n)
    z = np.abs(emp - tab) / sd
    worst = np.unravel_index(z.argmax(), z.shape)
    assert z.max() < 4.5, (TYPES[worst[0]], MODEL.locations[worst[1]], emp[worst], tab[worst])
    per_loc = truth.sum(axis=1)  # [scene, location]: number of types present
    sd_loc = per_loc.std(axis=0) / np.sqrt(n) + 1e-9
    z_loc = np.abs(per_loc.mean(axis=0) - tab.sum(axis=0)) / sd_loc
    assert z_loc.max() < 4.0, dict(zip(MODEL.locations, np.round(z_loc, 1)))


def test_prior_is_the_generators_scene_distribution(scenes):
    belief = SceneBelief.from_view(locations_only(scenes[0]), frozenset())
    assert_matches(scenes, belief)
    counts = np.array([[len(w.of_type(t)) for t in ("box", "apple", "sock")] for w in scenes])
    for j, t in enumerate(("box", "apple", "sock")):
        emp = np.bincount(counts[:, j], minlength=MODEL.max_count + 1) / len(scenes)
        assert np.abs(emp - belief.count_distribution(t)).max() < 0.06


def test_an_empty_seen_place_conditions_every_type(scenes):
    accepted = [w for w in scenes if not w.contents("oven")]
    belief = SceneBelief.from_view(locations_only(scenes[0]), frozenset({"oven"}))
    assert belief.type_table()[1][:, L_INDEX["oven"]].max() == 0.0
    assert_matches(accepted, belief)


def test_a_known_receptacle_carries_what_may_be_in_it(scenes):
    """package#2 is known to stand at the shelf, closed: things in it rest at the shelf (the receptacle's place
    enters every type that may start in a package)."""
    accepted = [w for w in scenes if w["package#2"].container == "shelf"]
    ws = World({**locations_only(scenes[0]).objects, "package#2": accepted[0]["package#2"]}, human_at="floor")
    belief = SceneBelief.from_view(ws, frozenset())
    assert belief.p_object_at("package#2")[L_INDEX["shelf"]] == 1.0
    assert_matches(accepted, belief)


def _episodes(n=6, seed=515):
    gen = Generator.load()
    return [episode_from_dict(generate_episode(gen, seed, i), episode_id=f"g{i}") for i in range(n)]


@pytest.fixture(scope="module")
def episodes():
    return _episodes()


def _everything(world: World):
    visited = [loc for loc in world.locations]
    opened = [o.name for o in world if o.openable and not o.is_open and (o.is_location or o.is_receptacle)]
    return visited, opened


def test_everything_seen_is_a_point_mass(episodes):
    for ep in episodes:
        world = ep.observation.world
        visited, opened = _everything(world)
        ws, seen = partial_view(world, visited, opened)
        belief = SceneBelief.from_view(ws, seen, ep.observation.actions)
        opened_world = world.with_objects(world[n].with_state("open", True) for n in opened)
        _, tab = belief.type_table()
        assert np.array_equal(tab, truth_table(world).astype(float)), ep.id
        for t in ("box", "apple", "notebook", "sock"):
            d = belief.count_distribution(t)
            assert d.max() == 1.0 and int(d.argmax()) == len(world.of_type(t))
        rng = np.random.default_rng(0)
        for _ in range(2):
            assert belief.sample_world(rng) == opened_world, ep.id
        assert belief.relaxed_subclasses == () and not belief.inconsistent


def test_seen_containers_are_exact_in_every_sample(episodes):
    rng = np.random.default_rng(7)
    for ep in episodes:
        world = ep.observation.world
        places = [loc for loc in world.locations if loc != "floor"]
        visited = list(rng.choice(places, size=5, replace=False))
        ws, seen = partial_view(world, visited)
        belief = SceneBelief.from_view(ws, seen, ep.observation.actions)
        assert not belief.inconsistent
        for w in belief.sample_worlds(10, rng):
            for c in seen:
                assert w.contents(c) == world.contents(c) or sorted(w.contents(c)) == sorted(world.contents(c))
                for name in w.contents(c):
                    assert w[name] == world[name]
            for name in ws.objects:  # every known object as seen
                assert w[name] == ws[name]
        _, tab = belief.type_table()
        truth = truth_table(world)
        for loc in seen & set(world.locations):  # a place whose receptacles are all seen too: exact
            if all(r in seen for r in world.contents(loc) if world[r].is_receptacle):
                assert np.array_equal(tab[:, L_INDEX[loc]], truth[:, L_INDEX[loc]].astype(float))


def test_the_humans_actions_place_what_they_name():
    ep = _episodes(1, seed=3)[0]
    actions = ep.observation.actions
    picks = [a for a in actions if a.verb == "pick"]
    assert picks, "the seed gives an episode with a pick-up"
    world = ep.observation.world
    ws, seen = partial_view(world)
    belief = SceneBelief.from_view(ws, seen, actions)
    for a in picks:
        x = a.target
        if x in ws:
            continue
        where = world.location_of(x)
        p = belief.p_object_at(x)
        assert belief.p_exists(x) == 1.0
        assert p[L_INDEX[where]] == 1.0 and p.sum() == 1.0
    opened = [a.target for a in actions if a.verb == "open" and a.target not in ws]
    w = belief.sample_world(np.random.default_rng(1))
    for name in opened:
        assert w[name].is_open


def test_a_seen_name_implies_the_lower_ones():
    rng = np.random.default_rng(3)
    placement = load_placement()
    for _ in range(200):
        world = sample_scene(placement, rng)
        on_floor = [n for n in world.contents("floor") if (world[n].index or 0) == 2 and not world[n].is_receptacle]
        if on_floor:
            break
    name = on_floor[0]
    t = world[name].type
    ws, seen = partial_view(world)
    belief = SceneBelief.from_view(ws, seen)
    assert belief.count_distribution(t)[3] == 1.0
    for k in (0, 1):
        other = f"{t}#{k}"
        if other in ws:
            continue
        assert belief.p_exists(other) == 1.0
        p = belief.p_object_at(other)
        assert p[L_INDEX["floor"]] == 0.0 and abs(p.sum() - 1.0) < 1e-12
    assert belief.p_exists(f"{t}#3") == 0.0


def test_a_placement_the_belief_cannot_condition_is_named(tmp_path):
    raw = json.loads((DEFAULT_DOMAIN / "placement.json").read_text())
    raw["scene"]["n_objects"]["RECEPTACLE"]["one_type"] = [1, 3]
    path = tmp_path / "placement.json"
    path.write_text(json.dumps(raw))
    with pytest.raises(SceneModelError, match=r"placement.json: field 'scene.n_objects.RECEPTACLE'"):
        SceneModel.from_placement(load_placement(path))


def test_marginals_are_consistent(episodes):
    """For each type: an unknown object's P(at L) sums to P(it exists); P(a thing of the type at L) lies between
    the largest P(one named object at L) and P(the type is present)."""
    rng = np.random.default_rng(11)
    for ep in episodes[:3]:
        world = ep.observation.world
        places = [loc for loc in world.locations if loc != "floor"]
        ws, seen = partial_view(world, list(rng.choice(places, size=6, replace=False)))
        belief = SceneBelief.from_view(ws, seen, ep.observation.actions)
        for t in TYPES:
            present = 1.0 - belief.count_distribution(t)[0]
            pt = belief.p_type_at(t)
            assert pt.max() <= present + 1e-12
            for k in range(MODEL.max_count):
                name = f"{t}#{k}"
                p = belief.p_object_at(name)
                if name not in ws:
                    assert abs(p.sum() - belief.p_exists(name)) < 1e-9, name
                assert np.all(p <= pt + 1e-12), name
