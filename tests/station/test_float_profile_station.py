"""The team's float profile at the station (issue 21), against a scripted float that keeps a profile:
the file round trip, the check before GO and its override, bad files refused whole, and a mission
that carries the profile it flew with."""

from __future__ import annotations

import json
from pathlib import Path

import crafted
import httpx
import pytest
from fake_espb import FakeEspb
from harness import RunningStation, make_settings, run_station
from profile_float import ProfileFloat

from float_station.errors import NoReply
from float_station.profiles import document
from float_station.profiles.service import report_from_packets
from float_station.profiles.store import EXPECTED_FILE
from float_station.testing import lan_address

LAN = lan_address()
TOKEN = "profile-token-1234"
SETTERS = ("COMPANY_SET", "PROFILE_SET", "SURFACE_OFFSET", "CONTROLLER_SET", "CASCADE_SET", "CONFIG_SET")


def team_file(**changes: object) -> str:
    """The team's float: 0.80 m x 0.15 m, 2 x 100 mL syringes, its own company and stroke."""
    p = document.defaults()
    p.values.update(
        {
            "company": "EX42",
            "float_length_m": 0.8,
            "hull_diameter_m": 0.15,
            "syringe_ml": 100.0,
            "stroke_s": 22.5,
            "kb_mps2": 0.11,
            "water_kg_m3": 996.79,
            **changes,
        }
    )
    return document.dumps(document.Profile(document.check_values(p.values), venue="fresh pool, 26 C"))


def apply(st: RunningStation, text: str) -> dict:
    r = st.http.post("/float/apply", params={"confirm": "true"}, content=text)
    assert r.status_code == 200, r.text
    return r.json()


def sent_setters(espb: FakeEspb) -> list[str]:
    return [line for line in espb.received if line.split(" ", 1)[0] in SETTERS]


def test_round_trip_file_to_float_to_config_get_to_export_is_bit_for_bit(
    st: RunningStation, espb: FakeEspb, pf: ProfileFloat, tmp_path: Path
) -> None:
    text = team_file()
    plan = st.http.post("/float/diff", content=text).json()
    assert not plan["same"] and {d["name"] for d in plan["differences"]} == {
        "company",
        "float_length_m",
        "hull_diameter_m",
        "syringe_ml",
        "stroke_s",
        "kb_mps2",
        "water_kg_m3",
    }
    body = apply(st, text)
    assert body["verified"] and body["hash"] == pf.hash == json.loads(text)["hash"]
    # only the fields that differ were sent, each through its own command
    assert (
        sorted(s.split()[0] for s in sent_setters(espb))
        == ["CASCADE_SET"] * 4 + ["COMPANY_SET"] + ["CONFIG_SET"] * 2
    )
    assert st.http.post("/float/read").status_code == 200
    exported = st.http.get("/float/export")
    assert exported.status_code == 200 and exported.content == text.encode()
    # the station now expects the team's file, kept in its data dir
    assert (tmp_path / EXPECTED_FILE).read_text() == text
    assert st.http.get("/float/expected").text == text
    state = st.http.get("/float").json()
    assert state["matches"] is True and state["differences"] == []


def test_apply_needs_confirm_and_sends_nothing_without_it(st: RunningStation, espb: FakeEspb) -> None:
    r = st.http.post("/float/apply", content=team_file())
    assert r.status_code == 400 and "confirm=true" in r.json()["detail"]
    r = st.http.post("/float/reset")
    assert r.status_code == 400 and "confirm=true" in r.json()["detail"]
    assert sent_setters(espb) == [] and "CONFIG_RESET" not in espb.received


BAD_FILES = {
    "out of range": (
        team_file().replace('"float_length_m": 0.8', '"float_length_m": 3.5'),
        "float_length_m must be 0.3..1.2 m; got 3.5",
    ),
    "NaN": (team_file().replace('"kb_mps2": 0.11', '"kb_mps2": NaN'), "kb_mps2 must be a finite number"),
    "infinity": (team_file().replace('"stroke_s": 22.5', '"stroke_s": 1e999'), "stroke_s must be a finite"),
    "unknown key": (
        team_file().replace('"company": "EX42"', '"company": "EX42", "hull_lenght_m": 0.8'),
        "unknown field 'hull_lenght_m'",
    ),
    "wrong version": (
        team_file().replace('"version": 1', '"version": 2'),
        "version 2 is not one this station reads: it reads version 1",
    ),
    "integer beyond any float": (
        team_file().replace('"stroke_s": 22.5', '"stroke_s": 1' + "0" * 400),
        "stroke_s must be",
    ),
    "text for a number": (
        team_file().replace('"syringe_ml": 100', '"syringe_ml": "100"'),
        "syringe_ml must be 2..300 mL; got '100'",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_bad_files_are_refused_with_the_reason_and_change_nothing(
    st: RunningStation, espb: FakeEspb, pf: ProfileFloat, tmp_path: Path, case: str
) -> None:
    good = team_file()
    apply(st, good)
    before, sets_before = pf.hash, len(sent_setters(espb))
    text, reason = BAD_FILES[case]
    for path in ("/float/apply?confirm=true", "/float/diff"):
        r = st.http.post(path, content=text)
        assert r.status_code == 422, r.text
        assert reason in r.json()["detail"] and "nothing changed" in r.json()["detail"]
    assert pf.hash == before and len(sent_setters(espb)) == sets_before  # nothing reached the float
    assert (tmp_path / EXPECTED_FILE).read_text() == good  # nor the station's expected profile


def test_a_hash_mismatch_blocks_go_naming_the_fields_and_the_override_flies(
    st: RunningStation, espb: FakeEspb, pf: ProfileFloat
) -> None:
    apply(st, team_file())
    # the float reboots into another profile (e.g. a firmware flashed with its defaults)
    pf.values["float_length_m"], pf.values["company"] = 0.6, "EX01"
    r = st.http.post("/commands/GO")
    assert r.status_code == 409, r.text
    detail = r.json()["detail"]
    assert "GO refused" in detail and "float_length_m 0.6 on the float, 0.8 expected" in detail
    assert "company EX01 on the float, EX42 expected" in detail and "force_profile=true" in detail
    assert {d["name"] for d in r.json()["differences"]} == {"company", "float_length_m"}
    assert "GO" not in espb.received
    # Flown as it is, it carries the placeholder company: that needs its own override.
    r = st.http.post("/commands/GO", params={"force_profile": "true"})
    assert r.status_code == 409 and "placeholder EX01" in r.json()["detail"], r.text
    assert "GO" not in espb.received
    r = st.http.post("/commands/GO", params={"force_profile": "true", "force_company": "true"})
    assert r.status_code == 200 and r.json()["ack"] == "GO_RECVD"
    espb.records = crafted.mission()
    m = st.http.post("/missions/download", params={"timeout_s": 10}).json()
    flown = st.http.get(f"/missions/{m['id']}").json()["profile"]
    assert flown["forced"] and flown["hash"] == pf.hash and flown["fields"]["float_length_m"] == 0.6


def test_go_reads_the_profile_first_when_status_hash_is_unknown(
    st: RunningStation, espb: FakeEspb, pf: ProfileFloat
) -> None:
    pf.values["company"] = "EX42"  # a team's float (GO refuses the placeholder EX01)
    start = len(espb.received)
    r = st.http.post("/commands/GO")  # no expected profile: GO goes, after reading the float's
    assert r.status_code == 200, r.text
    lines = espb.received[start:]
    assert lines.index("CONFIG_GET") < lines.index("GO")


def test_a_mission_carries_the_profile_it_flew_with_in_rest_json_and_csv_sidecar(
    st: RunningStation, espb: FakeEspb, pf: ProfileFloat
) -> None:
    text = team_file()
    apply(st, text)
    assert st.http.post("/commands/GO").status_code == 200
    espb.records = crafted.mission()
    m = st.http.post("/missions/download", params={"timeout_s": 10}).json()
    # the profile changes after the flight: the mission keeps the one it flew with
    apply(st, team_file(float_length_m=0.7))
    detail = st.http.get(f"/missions/{m['id']}").json()
    prof = detail["profile"]
    assert prof["hash"] == json.loads(text)["hash"] and prof["fields"]["float_length_m"] == 0.8
    assert prof["forced"] is False and prof["differences"] == []
    assert st.http.get("/missions").json()[-1]["profile"]["hash"] == prof["hash"]
    assert st.http.get(f"/missions/{m['id']}.json").json()["mission"]["profile"]["hash"] == prof["hash"]
    csv = st.http.get(f"/missions/{m['id']}.csv")
    assert csv.headers["x-float-profile-hash"] == prof["hash"]
    assert f"/api/v1/missions/{m['id']}.profile.json" in csv.headers["link"]
    assert csv.text.splitlines()[0].startswith("company_number,profile_id")  # the spec's columns stay
    sidecar = st.http.get(f"/missions/{m['id']}.profile.json")
    assert sidecar.status_code == 200
    again = document.parse(sidecar.content)
    assert again.hash == prof["hash"] and again.values == document.parse(text).values
    assert f"mission {m['id']}" in (again.comment or "")


def test_factory_reset_after_confirm_and_go_then_refused(st: RunningStation, pf: ProfileFloat) -> None:
    apply(st, team_file())
    r = st.http.post("/float/reset", params={"confirm": "true"})
    assert r.status_code == 200 and r.json()["float"]["hash"] == document.defaults().hash == pf.hash
    r = st.http.post("/commands/GO")
    assert r.status_code == 409 and "float_length_m 0.6 on the float, 0.8 expected" in r.json()["detail"]


def test_serve_float_profile_file_becomes_the_expected_profile(
    tmp_path: Path, espb: FakeEspb, pf: ProfileFloat
) -> None:
    path = tmp_path / "team.json"
    path.write_text(team_file())
    with run_station(make_settings(tmp_path, espb.url, float_profile_file=path)) as s:
        s.wait_linked()
        assert s.http.get("/float/expected").text == path.read_text()
        r = s.http.post("/commands/GO")  # the float still flies the defaults
        assert r.status_code == 409 and "kb_mps2 0.07 on the float, 0.11 expected" in r.json()["detail"]


@pytest.mark.skipif(LAN is None, reason="this machine has no non-loopback address")
def test_watchers_on_the_lan_cannot_make_the_station_send_config_get(
    tmp_path: Path, espb: FakeEspb, pf: ProfileFloat
) -> None:
    settings = make_settings(tmp_path, espb.url, host="0.0.0.0", control_token=TOKEN)
    with run_station(settings, bind="0.0.0.0") as s:
        s.wait_linked()
        remote = f"http://{LAN}:{settings.http_port}/api/v1"
        for method, path in (
            ("POST", "/float/read"),
            ("POST", "/float/diff"),
            ("POST", "/float/apply?confirm=true"),
            ("POST", "/float/reset?confirm=true"),
        ):
            r = httpx.request(method, remote + path, content=team_file(), timeout=5)
            assert r.status_code == 401, (path, r.text)
        assert httpx.get(remote + "/float", timeout=5).status_code == 200  # watching is open
        assert "CONFIG_GET" not in espb.received and sent_setters(espb) == []


def test_a_get_of_the_float_profile_never_sends_config_get(st: RunningStation, espb: FakeEspb) -> None:
    # A cross-site <img src=".../float?refresh=true"> from the team's own browser is a GET from this
    # computer: it must not make the station write to ESPB. Reading the float now is POST /float/read.
    for route in ("/float", "/float/export"):  # the old GET ?refresh=true is told of the POST
        r = st.http.get(route, params={"refresh": "true"})
        assert r.status_code == 405 and "POST /api/v1/float/read" in r.json()["detail"], r.text
    assert st.http.get("/float").status_code == 200
    r = st.http.get("/float/export")
    assert r.status_code == 404 and "POST /api/v1/float/read" in r.json()["detail"]
    assert "CONFIG_GET" not in espb.received
    assert st.http.post("/float/read").status_code == 200
    espb.wait_received(lambda line: line == "CONFIG_GET")
    assert st.http.get("/float/export").status_code == 200


@pytest.mark.parametrize("bad", ['"abc"', "[1]", '{"a": 1}', "null", "true"])
def test_a_config_get_answer_with_a_value_of_the_wrong_type_is_a_clear_error_and_go_still_flies(
    st: RunningStation, espb: FakeEspb, pf: ProfileFloat, monkeypatch: pytest.MonkeyPatch, bad: str
) -> None:
    # A corrupted frame or a hostile ESPB: kb_mps2 as text, a list, an object, null or a boolean made
    # the station's hash of the profile raise (a 500 on POST /float/read, and on GO itself).
    good = pf.config_lines
    monkeypatch.setattr(
        pf, "config_lines", lambda: [x.replace('"kb_mps2":0.07', f'"kb_mps2":{bad}') for x in good()]
    )
    assert any(bad in x for x in pf.config_lines())
    r = st.http.post("/float/read")
    assert r.status_code == 504, r.text
    assert "kb_mps2" in r.json()["detail"] and "not a number" in r.json()["detail"]
    assert st.http.get("/float").json()["float"] is None  # nothing of it was kept
    r = st.http.post("/commands/GO")  # no expected profile: GO flies, the failed read is logged
    assert r.status_code == 200, r.text


FRAMES = {
    "part as text": ({"part": "x"}, {}),
    "part as a list": ({"part": [1]}, {}),
    "hash of another shape": ({}, {"hash": "x" * 5000}),
    "hash as a list": ({}, {"hash": [1]}),
    "source as an object": ({}, {"source": {"a": 1}}),
    "experiment as text": ({}, {"experiment": "no"}),
}


@pytest.mark.parametrize("case", sorted(FRAMES))
def test_config_get_frames_of_another_shape_are_refused_not_stored(case: str) -> None:
    # A part number as text made sorting the parts raise (a 500); a 5000-character hash, an object for
    # the source or "no" for experiment (read as true) were shown and stored with each GO.
    part_extra, end_extra = FRAMES[case]
    values = dict(document.defaults().values)
    part = {"type": "float_profile", "part": 0, "fields": values, **part_extra}
    end = {"type": "float_profile_end", "fields": len(values), "hash": "0123abcd", "source": "stored"}
    with pytest.raises(NoReply, match="CONFIG_GET"):
        report_from_packets([part], {**end, **end_extra}, 0.0)
    assert report_from_packets([{**part, "part": 0}], end, 0.0).hash == "0123abcd"  # the shape ESPA sends
