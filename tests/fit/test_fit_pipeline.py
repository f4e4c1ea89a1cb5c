"""Pool to laptop on a hidden float: the fitting test plan flown in float-sim, `float-station fit` on
its log, the station serving the fitted twin (serve --scenario) applying the proposed settings, and
the rehearsal; then the tuned controller on the hidden float itself."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

from float_station.fit import plan, simrun
from float_station.fit.plant import REPO, Plant, library_path, params_of_scenario

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "station"))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "integration"))
from harness import run_station  # noqa: E402
from sim_harness import sim_settings  # noqa: E402

POPULATION = REPO / "build" / "bench" / "fit" / "fit_population"
CLI = Path(sys.executable).parent / "float-station"
pytestmark = [
    pytest.mark.sim,
    pytest.mark.built(simrun.sim_binary(), library_path(), POPULATION),
]


def hidden_float(index: int) -> dict:
    out = subprocess.run(
        [str(POPULATION), "--first", str(index), "--count", "1"], capture_output=True, text=True, check=True
    )
    return json.loads(out.stdout)


def cli(*args: str, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(CLI), *args], capture_output=True, text=True, timeout=timeout, check=False)


def test_fit_apply_and_rehearse(tmp_path: Path) -> None:
    f = hidden_float(2)
    truth, config = f["scenario"], f["config"]
    truth["run"]["go_at_s"] = plan.SOAK_S  # the plan after a soak, as docs/fit.md says
    value = {line.split()[1]: line.split()[2] for line in config}
    run = simrun.run(truth, [*config, *plan.PLAN_CASCADE, plan.PLAN_PROFILE], seed=11)
    log = tmp_path / "plan-dump.csv"
    log.write_text(run.flash_csv)

    geometry = ["--length", value["float_length_m"], "--diameter", f"{f['drawn']['hull_diameter_m']:.4f}"]
    geometry += ["--stroke-ml", f"{f['drawn']['syringe_ml']:.2f}", "--water", value["water_kg_m3"]]
    fitted = cli("fit", str(log), "-o", str(tmp_path), *geometry)
    assert fitted.returncode == 0, fitted.stderr
    assert "neutral_u_1_5m" in fitted.stdout and "±" in fitted.stdout
    scenario_file = tmp_path / "plan-dump.fit.scenario.json"
    report = json.loads((tmp_path / "plan-dump.fit.report.json").read_text())
    assert (tmp_path / "plan-dump.fit.png").read_bytes()[:4] == b"\x89PNG"
    hidden = Plant(params_of_scenario(truth))  # at the water's temperature: the soak is over
    assert abs(report["parameters"]["neutral_u_1_5m"]["value"] - hidden.neutral_u(1.5)) < 0.03
    assert abs(report["parameters"]["kb_mps2"]["value"] / hidden.kb_mps2() - 1) < 0.15

    # The station on the fitted twin: its name on /status, the fit of the log over REST, apply.
    scenario = json.loads(scenario_file.read_text())
    scenario["run"]["setup"] = config + scenario["run"]["setup"]  # the team's configuration first
    scenario_file.write_text(json.dumps(scenario))
    settings = sim_settings(
        tmp_path, sim_args=("--scenario", str(scenario_file)), sim_scenario=scenario["name"]
    )
    with run_station(settings) as st:
        st.wait_status(
            lambda b: b["bridge"] is not None and b["bridge"].get("state") == "CONNECTED", timeout=60
        )
        assert st.status()["simulator"]["scenario"] == "plan-dump"
        assert st.http.post("/fit/missions/999").status_code == 404
        job = st.http.post(
            "/fit/csv",
            params={"name": "plan-dump"},
            content=log.read_bytes(),
            headers={"Content-Type": "text/csv"},
        )
        assert job.status_code == 200, job.text
        body = job.json()
        deadline = time.monotonic() + 120
        while body["state"] == "running":
            assert time.monotonic() < deadline, "fit did not finish"
            time.sleep(0.3)
            body = st.http.get(f"/fit/jobs/{body['id']}").json()
        assert body["state"] == "done", body
        assert body["progress"]["plant_runs"] > 0
        assert st.http.get(f"/fit/jobs/{body['id']}/plot.png").headers["content-type"] == "image/png"
        r = st.http.post(f"/fit/jobs/{body['id']}/apply")
        assert r.status_code == 200, r.text
        applied = r.json()["applied"]
        assert [a["name"] for a in applied] == ["kb_mps2", "drag_per_m", "neutral_initial", "neutral_sigma"]
        assert {a["ack"] for a in applied} == {"CASCADE_SET_RECVD"}
        thin = st.http.post(
            "/fit/csv",
            content=b"time_s,depth_top_m,syringe_u\n0,1,0.5\n",
            headers={"Content-Type": "text/csv"},
        )
        assert thin.status_code == 422 and "DUMP_LOG" in thin.json()["detail"]

    rehearsal = cli("rehearse", str(scenario_file))
    assert rehearsal.returncode == 0, rehearsal.stdout + rehearsal.stderr
    assert "predicted MATE PASS" in rehearsal.stdout and "mission time" in rehearsal.stdout

    # The controller tuned from the fit on the hidden float itself (another seed).
    tuned = [line for line in scenario["run"]["setup"] if line not in config]
    flown = simrun.run(truth, [*config, *tuned], seed=12)
    assert flown.report["verdict"]["pass"], flown.report["verdict"]


def test_serve_refuses_a_scenario_it_cannot_read(tmp_path: Path) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    r = cli("serve", "--scenario", str(bad), "--port", "1", timeout=30)
    assert r.returncode == 2 and "not a readable JSON scenario" in r.stderr
    r = cli("serve", "--scenario", str(bad), "--serial", "/dev/null", timeout=30)
    assert r.returncode == 2 and "cannot go with --serial" in r.stderr


def test_the_fitting_plan_runs_from_the_station(tmp_path: Path) -> None:
    settings = sim_settings(tmp_path)
    with run_station(settings) as st:
        st.wait_status(
            lambda b: b["bridge"] is not None and b["bridge"].get("state") == "CONNECTED", timeout=60
        )
        # A team's float: its own cruise speed and a regional pool's shallower deep target.
        team = {"count": 2, "deep_bottom_m": 2.0, "shallow_top_m": 0.4, "tolerance_m": 0.33, "hold_s": 30}
        team |= {"descent_timeout_s": 180, "ascent_timeout_s": 120}
        for name, params in (
            ("CASCADE_SET", {"name": "v_max_mps", "value": 0.16}),
            ("PROFILE_SET", team),
        ):
            sent = st.http.post(f"/commands/{name}", json={"params": params})
            assert sent.status_code == 200, sent.text
            st.wait_status(lambda b: b["command"] is None, timeout=30)  # one command at a time
        r = st.http.post("/fit/plan", timeout=400)
        assert r.status_code == 200, r.text
        body = r.json()
        mission = body["mission"]["id"]
        assert body["mission"]["record_count"] > 0
        assert f"float-station fit {mission}" in body["next"] and "radio" in body["next"]
        # Afterwards the float has its own settings back, not the MATE defaults.
        assert body["profile_restored"]["deep_bottom_m"] == pytest.approx(2.0)
        after = st.http.post("/float/read").json()["float"]["fields"]
        assert after["v_max_mps"] == pytest.approx(0.16) and after["deep_bottom_m"] == pytest.approx(2.0)
        # The plan fetched the float's whole log over the radio: the 1-Hz samples DUMP_LOG would print.
        flash = (tmp_path / "sim" / simrun.FLASH_CSV).read_text()
        samples = [row for row in flash.splitlines()[1:] if ",sample," in row]
        assert len(samples) > 60
        assert body["flash_log"]["complete"] is True and body["flash_log"]["rows"] > len(samples)
        # The fit of the stored mission takes that radio log: no cable, no file.
        job = st.http.post(f"/fit/missions/{mission}", json={})
        assert job.status_code == 200, job.text
        deadline = time.monotonic() + 180
        fit = job.json()
        while fit["state"] == "running":
            assert time.monotonic() < deadline, "fit did not finish"
            time.sleep(0.3)
            fit = st.http.get(f"/fit/jobs/{fit['id']}").json()
        assert fit["state"] == "done", fit
        assert fit["report"]["samples"] > 60
        # The default float's profile, recorded at the plan's GO, gave the geometry.
        inputs = fit["report"]["geometry"]["inputs"]
        assert inputs["diameter_m"] == {"value": 0.1, "unit": "m", "source": "the mission's float profile"}
        assert inputs["stroke_ml"]["value"] == pytest.approx(38.9)
        # The twin flies the mission with the settings the float flew (its profile at GO), closed loop
        # from GO, and its prediction is drawn beside the measured trace.
        twin = fit["report"]["twin"]
        assert twin["setup_lines"] > 40 and "error" not in twin, twin
        # The bound is the float's own flight-to-flight scatter on this plan, not the twin's best run:
        # 19 runs of this test gave 4.9-21.6 cm (median 13); the same float flown 29 times with GO at
        # other moments differs from itself by up to 31 cm (p90 22 cm), because one second more at full
        # syringe as it leaves the surface is 0.2 m more overshoot (docs/fit.md). So the bound catches a
        # twin that flies another mission (a second profile: 64 cm) or none, not a plant error: closed
        # loop, the controller holds both at the same targets (drag x3: 23 cm); bench-fit judges those.
        assert twin["rms_m"] < 0.40, twin
        assert fit["report"]["truth_samples"] > 50  # float-sim's ground truth drawn beside them
