from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from fake_espb import FakeEspb
from harness import RunningStation, WsWatcher, make_settings, run_station, watching
from profile_float import ProfileFloat


@pytest.fixture
def espb() -> Iterator[FakeEspb]:
    peer = FakeEspb()
    yield peer
    peer.close()


@pytest.fixture
def station(tmp_path: Path, espb: FakeEspb) -> Iterator[RunningStation]:
    with run_station(make_settings(tmp_path, espb.url)) as st:
        st.wait_linked()
        yield st


@pytest.fixture
def ws(station: RunningStation) -> Iterator[WsWatcher]:
    with watching(station) as w:
        yield w


@pytest.fixture
def pf(espb: FakeEspb) -> ProfileFloat:
    """The scripted ESPB answers the float-profile commands as ESPA would (the factory defaults:
    company EX01)."""
    return ProfileFloat(espb)


@pytest.fixture
def st(tmp_path: Path, espb: FakeEspb, pf: ProfileFloat) -> Iterator[RunningStation]:
    """A station on that float."""
    with run_station(make_settings(tmp_path, espb.url)) as s:
        s.wait_linked()
        yield s
