"""Shared by the integration tests: where float-sim is and whether it is built."""

from __future__ import annotations

from pathlib import Path

import pytest

from float_station.settings import Settings

SIM = Settings().sim_binary
SIM_SPEED = 40.0  # a two-profile mission in seconds of wall time

needs_sim = pytest.mark.skipif(not SIM.is_file(), reason=f"{SIM} not built: run `make build`")


def sim_settings(tmp_path: Path, **kw: object) -> Settings:
    """A station on its embedded float-sim at SIM_SPEED, with fast polls; `kw` overrides fields."""
    s = Settings(
        port=None,
        sim_binary=SIM,
        sim_speed=SIM_SPEED,
        sim_data_dir=tmp_path / "sim",
        db_path=tmp_path / "station.sqlite3",
        status_poll_s=0.5,
        journal_flush_s=0.05,
    )
    for k, v in kw.items():
        setattr(s, k, v)
    return s
