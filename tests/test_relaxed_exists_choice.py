"""`_exists_choice` (planning/cost.py: the object an ∃x sub-goal's relaxed count fetches) is the reference's
min(fewest extra moves and opens, then name); the scan in name order with its early exit changes nothing."""
import itertools

from conftest import dev_files
from symbolic_fiser.episode import load_episode
from symbolic_fiser.planning.cost import CostModel, _exists_choice


def _reference(model, t, locations, opens):
    at = model.human_at
    return min((model.fetch(x) for x in model.of_type(t)),
               key=lambda f: (int(f.location != at and f.location not in locations) + len(f.closed - opens),
                              f.name))


def test_exists_choice_is_the_reference_min():
    checked = differs_from_first = 0
    for f in dev_files()[:6]:
        world = load_episode(f).observation.world
        model = CostModel(world)
        places = sorted({model.fetch(o.name).location for o in world if o.movable} - {None})
        closed = sorted({c for o in world if o.movable for c in model.fetch(o.name).closed})
        types = sorted({o.type for o in world if o.movable})
        for t in types:
            for k in (0, 1, 2):
                for locs in itertools.islice(itertools.combinations(places, k), 6):
                    for opens in (set(), set(closed[:1]), set(closed)):
                        got = _exists_choice(model, t, set(locs), opens)
                        assert got == _reference(model, t, set(locs), opens)
                        differs_from_first += got != model.fetches_by_name(t)[0]
                        checked += 1
    assert checked > 100 and differs_from_first > 0  # the choice is not always the first name
