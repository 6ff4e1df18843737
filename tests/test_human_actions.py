"""Issue 2, point 3: human actions parsed, applied forwards and backwards."""
import pytest

from symbolic_fiser.actions.human import ActionError, HumanAction, replay, rewind
from conftest import needs_dev
from scenes import tiny_world


def act(name, *args):
    return HumanAction.from_dict({"name": name, "arguments": ["h", *args]})


def test_parse_and_round_trip():
    a = act("human-pick-up-from-receptacle-at-location", "pencil#0", "box#0", "cabinet")
    assert (a.verb, a.target, a.container, a.location) == ("pick", "pencil#0", "box#0", "cabinet")
    assert HumanAction.from_dict(a.to_dict()) == a
    m = act("human-move", "floor", "bed")
    assert (m.verb, m.location, m.target) == ("move", "floor", "bed")


@pytest.mark.parametrize("d", [{"name": "human-fly", "arguments": ["h"]}, {"name": "human-move"},
                               {"name": "human-move", "arguments": ["h", "floor"]}, "move",
                               {"name": "human-move", "arguments": ["h", "floor", 3]}])
def test_unreadable_human_actions(d):
    with pytest.raises(ActionError):
        HumanAction.from_dict(d)


def test_apply_and_undo_are_inverse():
    w = tiny_world()
    actions = [act("human-move", "floor", "cabinet"), act("human-open-location", "cabinet"),
               act("human-open-receptacle-at-location", "box#0", "cabinet"),
               act("human-pick-up-from-receptacle-at-location", "pencil#0", "box#0", "cabinet"),
               act("human-move", "cabinet", "table"), act("human-put-ontop-location", "pencil#0", "table")]
    states = replay(w, actions)
    end = states[-1]
    assert end.is_ontop("pencil#0", "table") and end["cabinet"].is_open and end["box#0"].is_open
    assert states[4].human_holding == "pencil#0"
    back = rewind(end, actions)
    assert back.objects == w.objects and back.human_holding is None


def test_inapplicable_human_actions():
    w = tiny_world()
    with pytest.raises(ActionError, match="not in/on"):
        act("human-pick-up-at-location", "pencil#0", "cabinet").apply(w)
    held = act("human-pick-up-at-location", "notebook#1", "bed").apply(w)
    with pytest.raises(ActionError, match="while holding"):
        act("human-pick-up-at-location", "notebook#0", "sofa").apply(held)
    with pytest.raises(ActionError, match="but holds"):
        act("human-put-ontop-location", "notebook#0", "table").apply(held)
    with pytest.raises(ActionError, match="unknown object"):
        act("human-move", "floor", "attic").apply(w)


@needs_dev
def test_possible_solution_replays_from_the_initial_world(dev_episodes):
    for ep in dev_episodes[::10]:
        states = replay(ep.truth.initial_world, ep.truth.possible_solution)
        assert states[len(ep.observation.actions)].objects == ep.observation.world.objects, ep.id
