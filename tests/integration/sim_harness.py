"""Shared by the integration tests: where float-sim is and whether it is built."""

from __future__ import annotations

from pathlib import Path

import pytest

from float_station.settings import Settings
from float_station.testing import name_the_team

SIM = Settings().sim_binary
SIM_SPEED = 40.0  # a two-profile mission in seconds of wall time


def fly_as_team(st: object) -> None:
    """The float's company number set to the team's before GO (the station refuses EX01)."""
    name_the_team(f"{st.base}/api/v1")  # type: ignore[attr-defined]


# The one marker of a test that flies float-sim: skipped when it is not built, failed under CI
# (tests/conftest.py).
needs_sim = pytest.mark.sim


def sim_settings(tmp_path: Path, **kw: object) -> Settings:
    """A station that starts its embedded float-sim (at SIM_SPEED, data under ``tmp_path``)."""
    s = Settings(
        port=None,
        sim_binary=SIM,
        sim_speed=SIM_SPEED,
        sim_data_dir=tmp_path / "sim",
        db_path=tmp_path / "station.sqlite3",
        status_poll_s=0.5,
        journal_flush_s=0.05,
        # These tests download with LISTENING themselves; the automatic download has its own tests.
        auto_download=False,
    )
    for k, v in kw.items():
        setattr(s, k, v)
    return s
