"""Float, bridge and station of one release (issue 25): each reports the contract hash it was built
from, and the station says plainly which side differs (releases.py, GET /status `releases`)."""

from __future__ import annotations

import pytest
from fake_espb import FakeEspb
from harness import RunningStation, watching

from float_station import protocol as p
from float_station import releases
from float_station.contract_gen import CONTRACT_HASH

BASE = "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12450 | RSSI: -63"


def _status(line: str) -> p.BridgeStatus:
    ev = p.parse_line(line, 1.0)
    assert isinstance(ev, p.StatusLine), ev
    return ev.status


def test_status_carries_the_bridges_and_the_floats_contract_last() -> None:
    full = _status(f"{BASE} | HIL | CFG 0a1b2c3d | CURRENT: 65 | CONTRACT 1234abcd/0badf00d")
    assert (full.bridge_contract, full.float_contract) == ("1234abcd", "0badf00d")
    assert (full.config_hash, full.current_ma, full.hil) == ("0a1b2c3d", 65, True)
    bridge_only = _status(f"{BASE} | CONTRACT 1234abcd")
    assert (bridge_only.bridge_contract, bridge_only.float_contract) == ("1234abcd", None)
    older = _status(BASE)
    assert (older.bridge_contract, older.float_contract) == (None, None)


@pytest.mark.parametrize(
    "line",
    [
        f"{BASE} | CONTRACT 1234ABCD",  # not lowercase hex
        f"{BASE} | CONTRACT 1234abc",  # 7 digits
        f"{BASE} | CONTRACT 1234abcd/",  # a slash without the float's
        f"{BASE} | CONTRACT 1234abcd | CFG 0a1b2c3d",  # out of order: the contract comes last
    ],
)
def test_a_malformed_contract_suffix_is_not_a_status_line(line: str) -> None:
    assert not isinstance(p.parse_line(line, 1.0), p.StatusLine)


def test_the_check_names_the_side_of_another_release() -> None:
    same = releases.check(_status(f"{BASE} | CONTRACT {CONTRACT_HASH}/{CONTRACT_HASH}"))
    assert same["agree"] is True
    other = releases.check(_status(f"{BASE} | CONTRACT {CONTRACT_HASH}/0badf00d"))
    assert other["agree"] is False and other["float"] == "0badf00d"
    want = f"the float (ESPA) runs contract 0badf00d, this station {CONTRACT_HASH}"
    assert other["detail"].startswith(want)
    bridge = releases.check(_status(f"{BASE} | CONTRACT 11111111/{CONTRACT_HASH}"))
    assert bridge["agree"] is False and bridge["detail"].startswith("ESPB runs contract 11111111")
    assert releases.check(_status(BASE))["agree"] is None, "an older ESPB: not known, not an alarm"
    assert releases.check(_status(f"{BASE} | CONTRACT {CONTRACT_HASH}"))["agree"] is None
    assert releases.check(None)["agree"] is None


def test_the_station_reports_a_float_of_another_release(espb: FakeEspb, station: RunningStation) -> None:
    body = station.status()
    assert body["releases"]["station"] == CONTRACT_HASH
    assert body["releases"]["agree"] is None, "this scripted ESPB reports no contract"
    espb.contract = f"{CONTRACT_HASH}/0badf00d"
    station.http.post("/status/refresh")
    body = station.wait_status(lambda b: b["releases"]["agree"] is not None)
    assert body["releases"]["agree"] is False
    assert "the float (ESPA) runs contract 0badf00d" in body["releases"]["detail"]
    assert body["bridge"]["float_contract"] == "0badf00d"
    espb.contract = f"{CONTRACT_HASH}/{CONTRACT_HASH}"
    station.http.post("/status/refresh")
    assert station.wait_status(lambda b: b["releases"]["agree"] is True)["releases"]["float"] == CONTRACT_HASH


def test_every_status_event_carries_the_stations_verdict(espb: FakeEspb, station: RunningStation) -> None:
    """The dashboard's checklist shows the station's verdict from the WebSocket, never judges it again."""
    with watching(station) as ws:
        espb.contract = f"{CONTRACT_HASH}/0badf00d"
        station.http.post("/status/refresh")
        ev = ws.wait_for(lambda e: e.get("type") == "status" and e["releases"]["agree"] is False)
        assert ev["releases"]["float"] == "0badf00d" and "0badf00d" in ev["releases"]["detail"]
