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


def test_plain_handover_equals_the_relaxed_count_per_candidate():
    """`CostModel.handover`'s one-pass form for parts without ∃x or states (`_handover_plain`) gives what
    `_relaxed` with each candidate held gives, on the whole benchmark's goals (goal 0's concrete fillings among
    them) in the worlds before and after the human acted."""
    import numpy as np
    from conftest import full_dev_files
    from symbolic_fiser import logic
    from symbolic_fiser.episode import load_episode
    from symbolic_fiser.inference import infer_goals
    from symbolic_fiser.planning import cost as C
    files = full_dev_files()
    if not files:
        import pytest
        pytest.skip("../shared/data/hmt-full-dev not present")

    def reference(model, goal):
        parts = [p for p in model.parts(goal) if not p.satisfied]
        if not parts:
            return {}
        before = C._relaxed(model, parts, None)
        out = {}
        for p in parts:
            for x in p.candidates + (model.state_handovers(p) if p.states else ()):
                if x not in out and (after := C._relaxed(model, parts, x)) <= before:
                    out[x] = 1 - after
        return out

    domain = logic.load_domain(space="full")
    rng = np.random.default_rng(0)
    plain = 0
    for f in files[::20]:
        post = infer_goals(load_episode(f).observation, domain)
        pick = set(post.most_probable(1 - 1e-4)[:100]) | set(
            rng.choice(len(post.goals), size=min(150, len(post.goals)), replace=False).tolist())
        for model in (post.model, C.CostModel(post.initial_world)):
            for i in sorted(pick):
                goal = post.goals[i]
                parts = [p for p in model.parts(goal) if not p.satisfied]
                plain += bool(parts) and all(p.exists_type is None and not p.states for p in parts)
                got, want = model.handover(goal), reference(model, goal)
                assert got == want and list(got) == list(want), goal.key
    assert plain > 100  # the one-pass form was exercised
