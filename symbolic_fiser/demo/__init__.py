"""The demo: small hand-designed episodes that ship with the package (written by `build.py`, never copied from
benchmark files), and the default agent the `demo` command runs."""
from pathlib import Path

#: The agent `symbolic-fiser demo` runs by default. The lead switches this to "fiser" once that agent lands.
DEFAULT_AGENT = "oracle"

EPISODES_DIR = Path(__file__).resolve().parent / "episodes"


def embedded_episodes() -> list[Path]:
    return sorted(EPISODES_DIR.glob("*.json"))
