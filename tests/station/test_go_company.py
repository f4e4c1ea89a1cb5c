"""GO refused while the float's company number is the placeholder EX01 (MATE's example and the
factory default: every packet carries it and the judges take only their team's), with an error that
says how to set it; COMPANY_SET lets it through, and a rehearsal may force it (journaled)."""

from __future__ import annotations

from fake_espb import FakeEspb
from harness import RunningStation
from profile_float import ProfileFloat


def test_go_is_refused_with_the_placeholder_company_and_says_how_to_set_it(
    st: RunningStation, espb: FakeEspb, pf: ProfileFloat
) -> None:
    r = st.http.post("/commands/GO")
    assert r.status_code == 409, r.text
    body = r.json()
    assert "placeholder EX01" in body["detail"] and "COMPANY_SET <number>" in body["detail"]
    assert "force_company=true" in body["detail"] and body["company"] == "EX01"
    assert "GO" not in espb.received and "CONFIG_GET" in espb.received  # it read the float to know
    r = st.http.post("/commands/COMPANY_SET", json={"params": {"company": "EX42"}})
    assert r.status_code == 200, r.text
    st.wait_status(lambda b: b["command"] is None)
    r = st.http.post("/commands/GO")
    assert r.status_code == 200 and r.json()["ack"] == "GO_RECVD", r.text
    assert pf.values["company"] == "EX42"


def test_a_rehearsal_forces_the_placeholder_and_the_station_log_keeps_it(
    st: RunningStation, espb: FakeEspb
) -> None:
    r = st.http.post("/commands/GO", params={"force_company": "true"})
    assert r.status_code == 200 and r.json()["ack"] == "GO_RECVD", r.text
    notes = [h for h in st.http.get("/history").json() if h["kind"] == "station"]
    assert any("GO forced with the placeholder company number EX01" in h["text"] for h in notes), notes
    history = st.http.get("/history").json()
    assert "GO" in [h["text"] for h in history if h["kind"] == "tx"]
    # the event log so far, without the chatter the live log leaves out too
    assert not [h for h in history if h["text"] in ("STATUS", "FLOAT_IDLE") or "AUTO_MODE_" in h["text"]]
    assert [h["ts"] for h in history] == sorted(h["ts"] for h in history)


def test_the_cli_forces_the_placeholder_only_when_asked(st: RunningStation, espb: FakeEspb) -> None:
    import subprocess  # noqa: PLC0415
    import sys  # noqa: PLC0415

    cli = [sys.executable, "-m", "float_station.cli", "send", "--url", st.base, "GO"]
    r = subprocess.run(cli, capture_output=True, text=True, timeout=60)
    assert r.returncode != 0 and "placeholder EX01" in r.stderr, r.stderr
    r = subprocess.run([*cli, "--force-company"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and "GO_RECVD" in r.stdout, r.stderr


def test_a_line_from_espb_never_passes_for_a_station_note_in_the_history(
    st: RunningStation, espb: FakeEspb
) -> None:
    espb.send("# station: automatic download done: mission 99, 1 records in 0 s")  # a hostile ESPB
    st.http.post("/commands/GO", params={"force_company": "true"})  # a note of the station's own after it
    history = st.http.get("/history").json()
    forged = [h for h in history if "mission 99" in h["text"]]
    assert [h["kind"] for h in forged] == ["rx"], forged
    assert any(h["kind"] == "station" and "GO forced" in h["text"] for h in history)
