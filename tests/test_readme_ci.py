"""Issue 2, point 8: the README's two commands, and CI calling the README's test command."""
import re

from conftest import ROOT


def _bash_blocks():
    return re.findall(r"```bash\n(.*?)```", (ROOT / "README.md").read_text(), re.S)


def test_readme_has_install_demo_and_test_commands():
    blocks = _bash_blocks()
    assert 'pip install -e ".[dev]"' in blocks[0] and "symbolic-fiser demo" in blocks[0]
    assert blocks[1].strip() == "python -m pytest -q"


def test_ci_installs_dev_extra_and_runs_the_readme_test_command():
    ci = (ROOT / ".ci" / "run").read_text()
    assert ci.startswith("#!/usr/bin/env bash") and "set -euo pipefail" in ci
    assert 'pip install ".[dev]"' in ci
    assert _bash_blocks()[1].strip() in ci


def test_domain_ships_inside_the_package():
    """symbolic_fiser/_domains links to domains/, so a non-editable install carries the HandMeThat domain
    (package-data patterns **/*.txt, **/*.goals) and logic.default_domain_path finds it there."""
    link = ROOT / "symbolic_fiser" / "_domains"
    assert link.is_symlink() and link.resolve() == (ROOT / "domains").resolve()
    assert (link / "handmethat" / "templates.goals").is_file()
