"""README is what a new teammate follows on the pool deck: its promises are checked here."""

from __future__ import annotations

import re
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


def test_readme_stays_the_deck_routine_in_at_most_200_lines() -> None:
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 200, "README is the deck routine: move the rest to docs/ and link it"
    steps = re.findall(r"^\*\*(\d)\. ", text, flags=re.M)
    assert steps == [str(n) for n in range(1, len(steps) + 1)] and len(steps) >= 8, steps


LINK = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")


@pytest.mark.parametrize("page", ["README.md", *sorted(p.name for p in (ROOT / "docs").glob("*.md"))])
def test_every_relative_link_and_picture_exists(page: str) -> None:
    """The move from README to docs/ (and any later one) leaves no link pointing at nothing."""
    path = ROOT / page if page == "README.md" else ROOT / "docs" / page
    targets = [t for t in LINK.findall(path.read_text()) if not re.match(r"^[a-z]+:", t)]
    missing = [t for t in targets if not (path.parent / t).exists()]
    assert not missing, f"{page} links to {missing}, which do not exist"


def test_ci_runs_the_readme_test_command() -> None:
    assert "make test" in (ROOT / ".ci" / "run").read_text()


@pytest.mark.sim
def test_the_command_table_matches_the_firmware_table() -> None:
    page = command_table.PAGE.read_text()
    expected = command_table.render(command_table.load_protocol(SIM))
    assert command_table.splice(page, expected) == page, (
        "docs/commands.md's command table is stale: run `.venv/bin/python tools/command_table.py --write`"
    )
