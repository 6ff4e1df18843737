import json

import pytest

from symbolic_fiser.actions.human import HumanAction
from symbolic_fiser.episode import EpisodeError, Observation, load_episode
from conftest import dev_files, needs_dev


@needs_dev
def test_initial_world_reconstructed_on_every_dev_episode(dev_episodes):
    assert len(dev_episodes) == len(dev_files()) > 0
    for ep in dev_episodes:
        w0 = ep.observation.initial_world
        assert w0.objects == ep.truth.initial_world.objects, ep.id
        assert w0.human_holding is None


def test_bad_json_names_file(tmp_path):
    p = tmp_path / "bad.json"
    p.write_text("{not json")
    with pytest.raises(EpisodeError) as e:
        load_episode(p)
    assert "bad.json" in str(e.value) and e.value.field == "<json>"


@needs_dev
def test_human_action_narration_matches_the_benchmark_text():
    for path in dev_files()[::10]:
        raw = json.loads(path.read_text())
        lines = raw["task_description"].strip().split("\n")[1:-1]
        assert [HumanAction.from_dict(a).narration() for a in raw["action_list"]] == lines, path.name
