import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SHARED = Path(os.environ.get("SYMBOLIC_FISER_SHARED", ROOT.parent / "shared"))
DEV = SHARED / "data" / "hmt-v2-dev"


def dev_files():
    return sorted(DEV.glob("*.json")) if DEV.is_dir() else []


needs_dev = pytest.mark.skipif(not dev_files(), reason="../shared/data/hmt-v2-dev not present")

#: real episodes of every kind and goal of the whole benchmark (spec section 10)
FULL_DEV = SHARED / "data" / "hmt-full-dev"


def full_dev_files():
    return sorted(FULL_DEV.glob("*.json")) if FULL_DEV.is_dir() else []


needs_full_dev = pytest.mark.skipif(not full_dev_files(), reason="../shared/data/hmt-full-dev not present")


@pytest.fixture(scope="session")
def dev_episodes():
    """All dev episodes, loaded once. The cyclic GC is paused while loading (keeping ~160k live objects would
    trigger repeated full collections: 2-3x the load time) and the result is frozen out of later collections."""
    import gc
    from symbolic_fiser.episode import load_episode
    gc.disable()
    try:
        episodes = [load_episode(f) for f in dev_files()]
    finally:
        gc.enable()
    gc.freeze()
    return episodes
