"""Shared by every test folder: the markers of tests that need a built artefact, and ``unit``.

- ``@pytest.mark.sim`` (``sim_harness.needs_sim``): needs build/float-sim (or $FLOAT_SIM);
- ``@pytest.mark.built(path, ...)``: needs other artefacts of `make build` (a path relative to the
  repository, or absolute).

Where one is missing the test is skipped on a developer's machine (with the command that builds it),
but fails when the ``CI`` environment variable is set: a CI run that forgot to build must not pass
without the tests that fly float-sim.

``unit`` is given to every test that needs neither float-sim nor a browser nor a running station
(the scripted ESPB and the station fixtures): `make check` runs those, `make test` everything.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from float_station.testing import SIM

REPO = Path(__file__).resolve().parents[1]
# Fixtures that start a scripted ESPB or a station (tests/station/conftest.py and its neighbours).
RUNNING_FIXTURES = frozenset({"espb", "station", "ws", "st", "pf", "judged", "synced"})


def missing_artefacts(item: pytest.Item) -> list[Path]:
    """The artefacts a test's markers ask for that are not built."""
    needed: list[Path] = []
    if item.get_closest_marker("sim") is not None:
        needed.append(SIM)
    for mark in item.iter_markers("built"):
        needed += [p if Path(p).is_absolute() else REPO / p for p in map(Path, mark.args)]
    return [p for p in needed if not p.is_file()]


def pytest_runtest_setup(item: pytest.Item) -> None:
    missing = missing_artefacts(item)
    if not missing:
        return
    names = ", ".join(str(p) for p in missing)
    if os.environ.get("CI"):
        pytest.fail(f"{names} not built, and CI is set: run `make build` before the tests", pytrace=False)
    pytest.skip(f"{names} not built: run `make build`")


def pytest_sessionstart(session: pytest.Session) -> None:
    """Screenshots show this run only (a state not reached leaves no old picture behind). Once, in the
    process that leads the run: under pytest-xdist the workers write them side by side."""
    if hasattr(session.config, "workerinput"):
        return
    for old in (REPO / "artifacts" / "screenshots").glob("*.png"):
        old.unlink()


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    # The longest files first (`long_pole(seconds)`, longest first): `make test` hands whole files to
    # its pytest-xdist workers in this order (--no-loadscope-reorder), so the minutes-long ones start at
    # once instead of holding up the end of the run.
    def pole(item: pytest.Item) -> float:
        mark = item.get_closest_marker("long_pole")
        return -float(mark.args[0]) if mark is not None else 0.0

    items.sort(key=pole)
    for item in items:
        heavy = any(item.get_closest_marker(m) for m in ("sim", "built", "browser"))
        if not heavy and not RUNNING_FIXTURES & set(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.unit)
