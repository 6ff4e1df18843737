"""The demo: episodes that ship with the package, and the default agent the `demo` command runs.

* `demo_episodes()`: the demo's default set, 12 episodes (3 per level) written by the project's own generator
  (`symbolic_fiser.generation.demo_set` rebuilds them byte-identically); never copied from benchmark files.
* `embedded_episodes()`: three small hand-designed episodes (written by `build.py`), used as test fixtures.
"""
from pathlib import Path

#: The agent `symbolic-fiser demo` runs by default.
from ..agents.registry import DEFAULT_AGENT  # noqa: F401  (re-exported: the demo runs the default agent)

EPISODES_DIR = Path(__file__).resolve().parent / "episodes"
DEMO_DIR = Path(__file__).resolve().parent / "generated"


def demo_episodes() -> list[Path]:
    return sorted(DEMO_DIR.glob("*.json"))


def embedded_episodes() -> list[Path]:
    return sorted(EPISODES_DIR.glob("*.json"))
