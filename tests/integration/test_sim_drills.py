"""Issue 14 items 5 and 7 on the real station and the real embedded float-sim: the Simulator panel's
drills reach float-sim's world through its control channel, bad drills say what is valid, every drill
is journaled, only operators may drill, the routes do not exist with a real ESPB, and a mission flown
on the simulator gets float-sim's ground truth as its overlay."""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from harness import RunningStation, WsWatcher, make_settings, of_type, run_station
from hostile import LAN  # this machine's non-loopback address: "another computer"
from sim_harness import SIM_SPEED, fly_as_team, needs_sim, sim_settings

pytestmark = [needs_sim, pytest.mark.sim]

TOKEN = "drill-token-for-tests"
KINDS = {
    "link_drop",
    "serial_close",
    "espa_reset",
    "pressure_stick",
    "lose_steps",
    "battery_sag",
    "pressure_invalid",
    "tof_dropout",
    "retrieve",
    "profile_power_cut",
}


def _ready(st: RunningStation) -> None:
    st.wait_status(
        lambda b: (b["bridge"] or {}).get("state") in ("CONNECTED", "CONNECTED_W_DATA"), timeout=30
    )


def test_the_panel_lists_every_fault_float_sim_knows(sim_station: RunningStation) -> None:
    body = sim_station.http.get("/sim").json()
    assert body["embedded"] is True and body["speed"] == SIM_SPEED
    assert {d["kind"] for d in body["drills"]} == KINDS
    sag = next(d for d in body["drills"] if d["kind"] == "battery_sag")
    assert sag["windowed"] is True and sag["value"]["max"] == 12.0


def test_radio_drop_cuts_the_float_link_until_it_is_ended_and_is_journaled(
    sim_station: RunningStation, sim_ws: WsWatcher
) -> None:
    _ready(sim_station)
    r = sim_station.http.post("/sim/faults", json={"kind": "link_drop"})
    assert r.status_code == 200, r.text
    assert [f["kind"] for f in r.json()["sim"]["active_faults"]] == ["link_drop"]
    sim_ws.wait_for(of_type("sim"))
    # ESPB hears nothing from the float: its STATUS says so (its link timeout, seconds at this pace).
    sim_station.wait_status(lambda b: (b["bridge"] or {}).get("link") == "CONN_LOST", timeout=30)
    r = sim_station.http.post("/sim/faults/link_drop/end")
    assert r.status_code == 200 and r.json()["reply"]["ended"] == 1
    assert r.json()["sim"]["active_faults"] == []
    sim_station.wait_status(lambda b: (b["bridge"] or {}).get("link") == "CONN_OK", timeout=30)
    journal = sim_station.http.get("/sim/drills").json()
    assert [d["command"] for d in journal] == ["fault link_drop 0", "fault-end link_drop"]
    assert all(d["ok"] and d["client"] == "127.0.0.1" for d in journal)
    log = [e.get("text", "") for e in sim_ws.events if e.get("type") == "sim"]
    assert any("fault link_drop injected" in t for t in log), log


def test_a_fault_with_a_duration_ends_by_itself(sim_station: RunningStation) -> None:
    r = sim_station.http.post("/sim/faults", json={"kind": "pressure_stick", "duration_s": 4})
    assert r.status_code == 200, r.text
    assert r.json()["sim"]["active_faults"][0]["ends_at_s"] == pytest.approx(r.json()["reply"]["at_s"] + 4)
    deadline_s = 20.0
    body = sim_station.http.get("/sim").json()
    import time

    t0 = time.monotonic()
    while body["active_faults"] and time.monotonic() - t0 < deadline_s:
        time.sleep(0.1)
        body = sim_station.http.get("/sim").json()
    assert body["active_faults"] == []


@pytest.mark.parametrize(
    ("body", "says"),
    [
        ({"kind": "flood"}, "valid: link_drop"),
        ({"kind": "battery_sag", "value": 40}, "[0, 12]"),
        ({"kind": "link_drop", "value": 1}, "takes no VALUE"),
        ({"kind": "link_drop", "duration_s": -1}, "duration_s"),
        ({"kind": "link_drop", "extra": 1}, "extra"),
    ],
)
def test_bad_drills_say_what_is_valid_and_change_nothing(
    sim_station: RunningStation, body: dict, says: str
) -> None:
    r = sim_station.http.post("/sim/faults", json=body)
    assert r.status_code == 422, r.text
    assert says in r.text
    assert sim_station.http.get("/sim").json()["active_faults"] == []


def test_non_finite_numbers_are_refused(sim_station: RunningStation) -> None:
    for path, text in (("/sim/loss", '{"rate": NaN}'), ("/sim/speed", '{"speed": Infinity}')):
        r = sim_station.http.post(path, content=text, headers={"Content-Type": "application/json"})
        assert r.status_code == 422, (path, r.text)
    assert sim_station.http.post("/sim/loss", json={"rate": 1.5}).status_code == 422


def test_pace_and_loss_rate(sim_station: RunningStation) -> None:
    r = sim_station.http.post("/sim/speed", json={"speed": 5})
    assert r.status_code == 200 and r.json()["reply"]["speed"] == 5
    r = sim_station.http.post("/sim/loss", json={"rate": 0.25})
    assert r.status_code == 200 and r.json()["sim"]["loss_rate"] == 0.25
    assert sim_station.http.get("/sim").json()["speed"] == 5


def test_espa_reset_and_serial_unplug_drills(sim_station: RunningStation, sim_ws: WsWatcher) -> None:
    _ready(sim_station)
    r = sim_station.http.post("/sim/faults", json={"kind": "espa_reset"})
    assert r.status_code == 200 and r.json()["reply"]["ended"] is True
    assert r.json()["sim"]["active_faults"] == []  # one event, nothing left running
    r = sim_station.http.post("/sim/serial/unplug")
    assert r.status_code == 200, r.text
    assert r.json()["sim"]["unplugged"] is True
    sim_ws.wait_for(lambda e: e.get("type") == "serial" and e.get("connected") is False, timeout=15)
    assert sim_station.http.post("/sim/serial/unplug").status_code == 409  # already out
    assert sim_station.http.post("/sim/serial/replug").status_code == 200
    sim_station.wait_status(lambda b: b["serial"]["connected"], timeout=20)


@pytest.fixture
def lan_station(tmp_path: Path) -> Iterator[RunningStation]:
    if LAN is None:
        pytest.skip("no non-loopback IPv4 address on this machine")
    settings = sim_settings(tmp_path, host="0.0.0.0", control_token=TOKEN)
    with run_station(settings, bind="0.0.0.0") as st:
        yield st


def test_watchers_on_another_computer_cannot_drill(lan_station: RunningStation) -> None:
    base = f"http://{LAN}:{lan_station.settings.http_port}/api/v1"
    with httpx.Client(base_url=base, timeout=10) as watcher:
        assert watcher.get("/sim").status_code == 200  # watching is open
        for path, body in (
            ("/sim/faults", {"kind": "link_drop"}),
            ("/sim/faults/link_drop/end", None),
            ("/sim/loss", {"rate": 1}),
            ("/sim/speed", {"speed": 50}),
            ("/sim/serial/unplug", None),
            ("/sim/serial/replug", None),
        ):
            r = watcher.post(path, json=body)
            assert r.status_code in (401, 403), (path, r.text)  # no token: watch only
        assert (
            watcher.post(
                "/sim/faults", json={"kind": "link_drop"}, headers={"X-Float-Token": "wrong-token-123"}
            ).status_code
            == 401
        )
        refused = lan_station.http.get("/sim/drills").json()
        # Every refused drill is journaled (who, what, why) and none reached float-sim.
        assert len(refused) == 7 and all(not d["ok"] and d["client"] == LAN for d in refused)
        assert refused[0]["command"] == "POST /api/v1/sim/faults" and refused[0]["reply"]["status"] in (
            401,
            403,
        )
        assert lan_station.http.get("/sim").json()["loss_rate"] is None  # the scenario's own
        r = watcher.post("/sim/loss", json={"rate": 0.1}, headers={"Authorization": f"Bearer {TOKEN}"})
        assert r.status_code == 200, r.text
        accepted = [d for d in lan_station.http.get("/sim/drills").json() if d["ok"]]
        assert len(accepted) == 1 and accepted[0]["client"] == LAN


def test_no_simulator_routes_with_a_real_espb(tmp_path: Path) -> None:
    settings = make_settings(tmp_path, str(tmp_path / "no-such-espb"))
    with run_station(settings) as st:
        assert st.http.get("/sim").status_code == 404
        assert st.http.post("/sim/faults", json={"kind": "link_drop"}).status_code == 404
        assert st.http.get("/missions/1/truth").status_code == 404
        assert "real ESPB" in st.http.get("/sim").json()["detail"]
        assert st.status()["serial"]["embedded_sim"] is False


def test_truth_overlay_of_a_mission_flown_on_the_simulator(
    sim_station: RunningStation, sim_ws: WsWatcher
) -> None:
    _ready(sim_station)
    r = sim_station.http.post("/commands/CONTROLLER_SET", json={"params": {"name": "cascade"}})
    assert r.status_code == 200, r.text
    sim_station.wait_status(lambda b: b["command"] is None)
    fly_as_team(sim_station)
    assert sim_station.http.post("/commands/GO").status_code == 200
    sim_ws.wait_for(of_type("command", command="GO", phase="done"), timeout=240)
    mission = sim_station.http.post("/missions/download", params={"timeout_s": 120}).json()
    body = sim_station.http.get(f"/missions/{mission['id']}/truth").json()
    assert body["available"] is True, body
    points = body["series"][0]["points"]
    records = sim_station.http.get(f"/missions/{mission['id']}").json()["records"]
    judged = [r["packet"] for r in records if r["packet"].get("kind") == "judge"]
    assert points[0]["t_s"] <= judged[0]["time_s"] + 1.0 and points[-1]["t_s"] > judged[-1]["time_s"]
    # The float's reported top depth against the truth at the same mission time: a good Bar02 and a
    # faithful time axis put them within a few centimetres.
    errors = []
    for p in judged:
        near = min(points, key=lambda q: abs(q["t_s"] - p["time_s"]))
        errors.append(p["depth_top_m"] - near["top_m"])
    rms = math.sqrt(sum(e * e for e in errors) / len(errors))
    assert rms < 0.1, (rms, errors[:10])
    # A mission with no truth (none flown here) says so rather than drawing nothing.
    assert sim_station.http.get("/missions/999/truth").status_code == 404
