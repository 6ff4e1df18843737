import numpy as np
from conftest import needs_dev
from language_world import kitchen

from symbolic_fiser.language import (MeaningSpace, Utterance, WorldFeatures, literal_objects, meaning_prior,
                                     parse_sentence)

W = kitchen()


def A(text):
    return set(literal_objects(parse_sentence(text, W), W))


def test_literal_objects_hierarchy_aware():
    assert A("Give me that.") == {o.name for o in W if not o.is_location}  # never a location
    assert A("Give me the food.") == {"apple#0", "carrot#0"}
    assert A("Give me the fruit.") == {"apple#0"}
    assert A("Give me the book.") == {"book#0", "book#1"}
    assert A("Give me the paper_product on the table.") == {"book#1"}
    assert A("Give me the tool in the cabinet.") == {"lamp#0", "knife#0"}
    assert A("Give me the one in the large red box (box 0).") == {"book#0"}
    assert A("Give me the one on the small tray.") == {"apple#0"}


def test_literal_objects_states():
    assert A("Give me the clean one.") == {"box#1", "tray#0", "book#1"}  # not dusty (stained: locations only)
    assert A("Give me the dusty one.") == {"box#0", "book#0"}
    assert A("Give me the toggled-off one.") == {"lamp#0"}  # toggled = True, as the benchmark writes it
    assert A("Give me the toggled-on one.") == set()
    assert A("Give me the not soaked thing.") == {"book#0", "book#1"}
    assert A("Give me the soaked one.") == {"sponge#0"}
    assert A("Give me the uncooked, unsliced food.") == {"apple#0"}
    assert A("Give me the closed, red receptacle.") == {"box#0"}
    assert A("Give me the small one.") == {"box#1", "tray#0"}
    assert A("Give me the cooked fruit.") == set()


def test_meaning_space_content_and_dedup():
    space = MeaningSpace(W)
    descs = [space.description(i) for i in range(len(space))]
    keys = [frozenset(d.to_dict().items()) for d in descs]
    assert len(set(keys)) == len(keys)  # deduplicated by content
    # the two books share {type: book}, {subclass: paper_product}, {soaked: False} ...: one meaning each
    i = space.index({"type": "book"})
    assert i is not None and space.objects(i) == ["book#0", "book#1"]
    # every subset of {category, position, states} of one object, category at 3 levels or absent
    book0 = [d for d in keys if d <= {("class", "THING"), ("subclass", "paper_product"), ("type", "book"),
                                      ("inside", "box#0"), ("soaked", False), ("dusty", True)}
             and sum(k in ("class", "subclass", "type") for k, _ in d) <= 1]
    assert len(book0) == 4 * 2 * 2 * 2
    # a meaning that a location matches is flagged (the dusty floor)
    assert space.touches_location[space.index({"dusty": True})]
    assert not space.touches_location[space.index({"dusty": True, "class": "THING"})]
    # extensions agree with literal semantics
    for j in range(0, len(space), 7):
        assert set(space.objects(j)) == set(literal_objects(space.description(j), W))


def test_generators_restrict_exactly():
    full = MeaningSpace(W)
    part = MeaningSpace(W, generators=["book#0", "book#1"])
    rewards = {"book#0": 0.5, "book#1": 1.0}
    pf, pp = meaning_prior(full, rewards), meaning_prior(part, rewards)
    assert np.isclose(pf.sum(), 1) and np.isclose(pp.sum(), 1)
    for i in np.flatnonzero(pf):
        j = part.index(full.description(i))
        assert j is not None and np.isclose(pf[i], pp[j])


def _fruit_world():
    from symbolic_fiser.world import world_from_dict
    return world_from_dict({
        "floor": {"class": "LOCATION", "subclass": "ontop", "type": "floor", "ability": ["has-ontop"], "states": {}},
        "apple#0": {"class": "FOOD", "subclass": "fruit", "type": "apple", "ability": [], "ontop": "floor",
                    "states": {}},
        "banana#0": {"class": "FOOD", "subclass": "fruit", "type": "banana", "ability": [], "ontop": "floor",
                     "states": {}},
    })


def test_meaning_prior_by_hand():
    space = MeaningSpace(_fruit_world())
    assert len(space) == 10  # {} + 3 shared categories + 2 types, each with or without "on the floor"
    assert space.touches_location[space.index({})]  # the empty meaning matches the floor
    p = meaning_prior(space, {"apple#0": 1.0, "banana#0": 0.0})
    # logits 3·(mean reward − 0.5·(keys − 1)):
    #   FOOD, fruit, floor: 1.5 each; apple 3; banana 0; FOOD+floor, fruit+floor 0; apple+floor 1.5;
    #   banana+floor −1.5; {} impossible (matches the floor)
    z = 4 * np.exp(1.5) + np.exp(3) + 3 + np.exp(-1.5)
    assert np.isclose(p[space.index({"type": "apple"})], np.exp(3) / z)  # 0.487094
    assert np.isclose(p[space.index({"type": "apple"})], 0.487094, atol=1e-6)
    assert np.isclose(p[space.index({"class": "FOOD"})], np.exp(1.5) / z)
    assert np.isclose(p[space.index({"type": "banana", "ontop": "floor"})], np.exp(-1.5) / z)
    assert p[space.index({})] == 0
    # banana not useful: only meanings inside {apple} remain: apple (3) and apple+floor (1.5)
    q = meaning_prior(space, {"apple#0": 1.0})
    assert np.isclose(q[space.index({"type": "apple"})], 1 / (1 + np.exp(-1.5)))  # 0.817574
    assert np.count_nonzero(q) == 2
    # the 0.001 cut: a very bad meaning is dropped and the rest renormalised
    r = meaning_prior(space, {"apple#0": 1.0, "banana#0": -2.0})
    assert r[space.index({"type": "banana", "ontop": "floor"})] == 0 and np.isclose(r.sum(), 1)


@needs_dev
def test_literal_objects_equal_benchmark_on_every_dev_episode(dev_episodes):
    """A(u) on the current world (the world when the human speaks) equals `_objects_in_utterance`."""
    for ep in dev_episodes:
        w = ep.observation.world
        u = parse_sentence(ep.observation.sentence, w)
        assert sorted(literal_objects(u, w)) == sorted(ep.truth.in_utterance), ep.id


@needs_dev
def test_meaning_extensions_and_usefulness_on_dev(dev_episodes):
    """The true meaning is in our meaning space, its extension is `_objects_in_meaning`, it matches only
    useful objects (no location); the sampled reading's extension is `_objects_in_rsa_meaning`."""
    for ep in dev_episodes[::3]:
        w, t = ep.observation.world, ep.truth
        fx = WorldFeatures(w)
        space = MeaningSpace(w, generators=t.useful, features=fx)
        i = space.index(Utterance.from_dict(t.meaning))
        assert i is not None, ep.id
        assert sorted(space.objects(i)) == sorted(t.meant), ep.id
        assert set(space.objects(i)) <= set(t.useful) and not space.touches_location[i], ep.id
        r = Utterance.from_dict(t.rsa_meaning)
        assert sorted(literal_objects(r, w)) == sorted(t.in_rsa_meaning), ep.id


@needs_dev
def test_listener_with_true_useful_objects_solves_levels_1_and_2(dev_episodes):
    """Diagnostics on truth (tests only): with the true A(g), whatever the rewards, every meaning with prior mass
    lies inside A(g) ∩ A(u), which is A(m) on levels 1-2: the top object must be in A(m)."""
    from symbolic_fiser.language import listen
    for ep in dev_episodes:
        t = ep.truth
        if t.level > 2:
            continue
        res = listen(ep.observation.sentence, ep.observation.world, [(1.0, {n: 1.0 for n in t.useful})])
        assert res.best() in t.meant, ep.id


@needs_dev
def test_hardness_level_matches_dev(dev_episodes):
    from symbolic_fiser.language import hardness_level
    for ep in dev_episodes:
        t = ep.truth
        assert hardness_level(t.useful, t.meant, t.in_utterance, t.in_rsa_meaning) == t.level, ep.id
