"""Shared by the integration tests: where float-sim is and whether it is built."""

from __future__ import annotations

import pytest

from float_station.settings import Settings

SIM = Settings().sim_binary
SIM_SPEED = 40.0  # a two-profile mission in seconds of wall time

needs_sim = pytest.mark.skipif(not SIM.is_file(), reason=f"{SIM} not built: run `make build`")
