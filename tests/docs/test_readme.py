"""README is what a new teammate follows on the pool deck: its promises are checked here."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SIM = ROOT / "build" / "float-sim"
sys.path.insert(0, str(ROOT / "tools"))

import command_table  # noqa: E402


def test_readme_opens_with_the_two_setup_commands() -> None:
    text = (ROOT / "README.md").read_text()
    first_block = text.split("```", 2)[1]
    assert "make run" in first_block and "make test" in first_block


def test_ci_runs_the_readme_test_command() -> None:
    assert "make test" in (ROOT / ".ci" / "run").read_text()


@pytest.mark.skipif(not SIM.exists(), reason="needs build/float-sim (make build)")
def test_readme_command_table_matches_the_firmware_table() -> None:
    readme = (ROOT / "README.md").read_text()
    expected = command_table.render(command_table.load_protocol(SIM))
    assert command_table.splice(readme, expected) == readme, (
        "README's command table is stale: run `.venv/bin/python tools/command_table.py --write`"
    )
