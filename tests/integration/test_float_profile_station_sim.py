"""The station's float-profile file against the real firmware in float-sim (issue 21): the team's file
applied through the command cycle, read back with CONFIG_GET and exported bit for bit; GO refused
while the float's profile differs, naming the fields, and flown with force_profile; a stored mission
shows the profile it flew with in REST, the CSV's sidecar, the JSON export and its replay."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from harness import RunningStation, run_station
from sim_harness import needs_sim, sim_settings

from float_station.profiles import document

pytestmark = [needs_sim, pytest.mark.sim]


@pytest.fixture
def st(tmp_path: Path) -> Iterator[RunningStation]:
    with run_station(sim_settings(tmp_path)) as s:
        s.wait_linked(timeout=30)
        _idle(s)
        yield s


def _idle(st: RunningStation, timeout: float = 120) -> dict[str, Any]:
    return st.wait_status(
        lambda b: (
            b["command"] is None and (b["bridge"] or {}).get("state") in ("CONNECTED", "CONNECTED_W_DATA")
        ),
        timeout,
    )


def team_file(**changes: object) -> str:
    """The team's float, different from the default in every group the station writes."""
    p = document.defaults()
    p.values.update(
        {
            "company": "EX42",
            "surface_offset_m": 0.12,
            "hull_diameter_m": 0.12,
            "syringe_ml": 57.4,
            "water_kg_m3": 996.79,
            "kb_mps2": 0.075,
            "hold_s": 30.0,
            **changes,
        }
    )
    return document.dumps(document.Profile(document.check_values(p.values), venue="fresh pool, 26 C"))


def test_file_to_float_to_config_get_to_export_bit_for_bit_then_go_checks_it(st: RunningStation) -> None:
    text = team_file()
    r = st.http.post("/float/apply", params={"confirm": "true"}, content=text)
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["verified"], body
    assert {c["command"] for c in body["sent"]} == {
        "COMPANY_SET",
        "SURFACE_OFFSET",
        "CONFIG_SET",
        "CASCADE_SET",
    }
    assert st.http.post("/float/read").status_code == 200
    exported = st.http.get("/float/export")
    assert exported.content == text.encode()  # bit for bit, the float's own CONFIG_GET
    # ESPA's STATUS hash is the file's
    st.wait_status(lambda b: (b["bridge"] or {}).get("config_hash") == json.loads(text)["hash"], timeout=20)

    # A change behind the station's back (by hand): GO is refused, naming the field.
    _idle(st)
    r = st.http.post("/commands/CASCADE_SET", json={"params": {"name": "kb_mps2", "value": 0.09}})
    assert r.status_code == 200, r.text
    _idle(st)
    r = st.http.post("/commands/GO")
    assert r.status_code == 409, r.text
    assert "kb_mps2 0.09 on the float, 0.075 expected" in r.json()["detail"]
    _idle(st)
    r = st.http.post("/commands/GO", params={"force_profile": "true"})
    assert r.status_code == 200 and r.json()["ack"] == "GO_RECVD", r.text
    body = st.wait_status(
        lambda b: b["command"] is None and (b["bridge"] or {}).get("state") == "CONNECTED_W_DATA", timeout=300
    )
    r = st.http.post("/missions/download")
    assert r.status_code == 200, r.text
    mission = r.json()
    detail = st.http.get(f"/missions/{mission['id']}").json()
    flown = detail["profile"]
    assert flown["forced"] and flown["differences"][0]["name"] == "kb_mps2"
    assert flown["fields"]["kb_mps2"] == 0.09 and flown["fields"]["company"] == "EX42"
    assert detail["company_number"] == "EX42"  # the float flew with the applied profile
    sidecar = document.parse(st.http.get(f"/missions/{mission['id']}.profile.json").content)
    assert sidecar.hash == flown["hash"] and sidecar.values["syringe_ml"] == 57.4
    csv = st.http.get(f"/missions/{mission['id']}.csv")
    assert csv.headers["x-float-profile-hash"] == flown["hash"]
    assert (
        st.http.get(f"/missions/{mission['id']}.json").json()["mission"]["profile"]["hash"] == flown["hash"]
    )
    replay = st.http.get(f"/missions/{mission['id']}/replay").json()
    assert replay["mission"]["profile"]["hash"] == flown["hash"]
