"""The dashboard's own logic, run as the browser loads it (ES modules from the station): parameter
validation, the bench-log reader and the mission model behind the judges' plot."""

from __future__ import annotations

import json
from typing import Any

import pytest
from playwright.sync_api import Page

from float_station.protocol import parse_line

from .conftest import Station

pytestmark = pytest.mark.browser


def run_module(page: Page, module: str, body: str, arg: Any = None) -> Any:
    """Imports /src/MODULE in the page and runs BODY (an async function of (m, arg)) on it."""
    script = (
        "async ([path, arg]) => { const m = await import(path);"
        f" return (async (m, arg) => {{ {body} }})(m, arg); }}"
    )
    return page.evaluate(script, [f"/src/{module}", arg])


def test_parameter_checks_name_the_parameter_and_the_range(page: Page, station: Station) -> None:
    results = run_module(
        page,
        "views/command_panel.js",
        """
        const u = {name: "u", kind: "f32", min: 0, max: 1, unit: ""};
        const freq = {name: "freq", kind: "u16", min: 0, max: 65535, unit: "steps/s"};
        const company = {name: "company", kind: "text", min: 1, max: 15, unit: ""};
        return [
          m.checkParam(u, "0.25"), m.checkParam(u, "1.01"), m.checkParam(u, ""), m.checkParam(u, "abc"),
          m.checkParam(freq, "12.5"), m.checkParam(freq, "1200"),
          m.checkParam(company, "EX01"), m.checkParam(company, "EX 01"), m.checkParam(company, ""),
        ];
        """,
    )
    assert results == [
        [0.25, None],
        [None, "u must be within 0 to 1"],
        [None, "u is required (0 to 1)"],
        [None, "u must be a number (0 to 1)"],
        [None, "freq must be a whole number (0 to 65535 steps/s)"],
        [1200, None],
        ["EX01", None],
        [None, "company may contain only A-Z a-z 0-9 _ -"],
        [None, "company must be 1 to 15 characters A-Z a-z 0-9 _ -"],
    ]


def test_bench_signals_become_depth_samples(page: Page, station: Station) -> None:
    # The station's typed signal events, as parsed from the float's SIG lines (signals.py).
    events = [
        parse_line(line, 1.0).as_event()
        for line in (
            "SIG bench_begin test=PID_STEP dur_s=60.0 target_m=1.500 controller=cascade",
            "SIG bench_sample t_ms=0 depth_m=0.100 u=0.3000 motor_pos=100",
            "SIG bench_sample t_ms=100 depth_m=0.120 u=0.3000 motor_pos=120",
            "SIG bench_sample t_ms=150 u=0.3000 motor_pos=120",
            "SIG busy cmd=GO state=executing job=PID_STEP",
            "SIG bench_end test=PID_STEP result=done",
            "SIG bench_sample t_ms=200 depth_m=0.500 u=0.2000 motor_pos=90",
        )
    ]
    samples = run_module(
        page,
        "bench_log.js",
        f"""
        const p = new m.BenchLogParser();
        return {json.dumps(events)}.map((e) => p.feed(e));
        """,
    )
    assert samples[0]["started"] == {
        "name": "PID_STEP",
        "title": "PID_STEP target=1.5 m 60 s cascade",
        "target_m": 1.5,
    }
    assert [(s["t_s"], s["depth_m"], s["target_m"]) for s in samples[1:3]] == [
        (0, 0.1, 1.5),
        (0.1, 0.12, 1.5),
    ]
    # A sample without a depth reading, or a signal of another type, is not a point of the chart;
    # after bench_end a sample is not part of any run.
    assert samples[3] is None and samples[4] is None
    assert samples[5] is None and samples[6] is None


def test_mission_model_uses_each_records_reference_and_the_verdicts_evidence(
    page: Page, station: Station
) -> None:
    mission = {
        "id": 7,
        "complete": True,
        "predescent": {
            "company_number": "EX01",
            "time": "0:00:01 FLOAT",
            "pressure_kpa": 101.3,
            "depth_m": 0.0,
        },
        "records": [
            {
                "seq": 0,
                "packet": {"profile_id": 0, "time_s": 0, "depth_m": 0.0, "kind": "pre_descent", "ref": "top"},
            },
            {
                "seq": 1,
                "packet": {"profile_id": 1, "time_s": 5, "depth_m": 0.5, "kind": "judge", "ref": "top"},
            },
            {
                "seq": 2,
                "packet": {"profile_id": 1, "time_s": 10, "depth_m": 2.5, "kind": "judge", "ref": "bottom"},
            },
            {
                "seq": 3,
                "packet": {"profile_id": 0, "time_s": 812, "depth_m": 1.0, "kind": "event", "ref": "bottom"},
            },
            {
                "seq": 4,
                "packet": {"profile_id": 2, "time_s": 15, "depth_m": 0.4, "kind": "judge", "ref": "top"},
            },
        ],
        "verdict": {
            "pass": False,
            "rules": {
                "deep_target_bottom_m": 2.5,
                "shallow_target_top_m": 0.4,
                "tolerance_m": 0.33,
                "float_length_m": 0.6,
            },
            "requirements": [
                {"id": "min_packets", "pass": False, "detail": "3 judge packets", "evidence": []}
            ],
            "profiles": [
                {
                    "profile_id": 1,
                    "pass": False,
                    "requirements": [
                        {
                            "id": "deep_hold",
                            "pass": False,
                            "detail": "run of 1",
                            "evidence": [{"seq": 2, "time_s": 10}],
                        }
                    ],
                }
            ],
        },
    }
    model = run_module(
        page,
        "mission_model.js",
        """
        const x = m.missionModel(arg);
        return {profiles: x.profiles, holds: x.holds.map(({seqs, ...h}) => ({...h, seqs})),
                checks: x.checklist, columns: x.columns, boundaries: x.boundaries};
        """,
        mission,
    )
    p1, p2 = model["profiles"]
    assert p1["id"] == 1 and p2["id"] == 2
    # Top-referenced 0.5 m -> bottom 1.1 m; bottom-referenced 2.5 m -> top 1.9 m; no event row plotted.
    assert [(pt["t"], pt["top"], pt["bottom"]) for pt in p1["points"]] == [(5, 0.5, 1.1), (10, 1.9, 2.5)]
    assert len(p2["points"]) == 1
    assert model["boundaries"] == [{"id": 1, "t": 5}, {"id": 2, "t": 15}]
    assert model["holds"] == [
        {"profile": 1, "kind": "deep_hold", "pass": False, "start": 10, "end": 10, "seqs": [2]}
    ]
    assert model["checks"]["pass"] is False
    assert [(c["id"], c["profile"], c["pass"]) for c in model["checks"]["items"]] == [
        ("min_packets", None, False),
        ("deep_hold", 1, False),
    ]
    assert model["columns"][:4] == ["profile_id", "time_s", "depth_m", "kind"]


def test_a_hil_mission_is_labelled_hil_and_a_wet_one_is_not(page: Page, station: Station) -> None:
    result = run_module(
        page,
        "mission_model.js",
        """
        const base = {id: 4, complete: true, record_count: 12, stored_at: 0, verdict: {pass: true},
                      records: []};
        return {
          hilLabel: m.missionLabel({...base, hil: true}),
          wetLabel: m.missionLabel({...base, hil: false}),
          hilModel: m.missionModel({...base, hil: true}).hil,
          wetModel: m.missionModel(base).hil,
        };
        """,
    )
    assert "HIL (simulated depth)" in result["hilLabel"]
    assert "HIL" not in result["wetLabel"]
    assert result["hilModel"] is True
    assert result["wetModel"] is False


def test_command_model_groups_confirms_and_prefills(page: Page, station: Station) -> None:
    got = run_module(
        page,
        "command_model.js",
        """
        const table = await (await fetch("/api/v1/commands")).json();
        const go = table.find((c) => c.name === "GO");
        const profileSet = table.find((c) => c.name === "PROFILE_SET");
        const cascadeSet = table.find((c) => c.name === "CASCADE_SET");
        const params = table.find((c) => c.name === "PARAMS");
        const floatValues = {
          profile: {type: "profile", count: 2, deep_bottom_m: 2.5, company_number: "EX07",
                    surface_offset_m: 0.1},
          cascade: {kp_outer: [0.8, 0, 5], tau_ms: [250, 20, 2000]},
        };
        return {
          groups: m.groupCommands(table).map((g) => [g.group, g.commands.length]),
          goIdle: m.confirmationFor(go, {bridge: {state: "CONNECTED"}}),
          goData: m.confirmationFor(go, {bridge: {state: "CONNECTED_W_DATA"}}),
          goIdleLine: m.confirmationFor(go, {bridge: null, floatIdle: "FLOAT_IDLE_W_DATA"}).warning !== null,
          home: m.confirmationFor(table.find((c) => c.name === "HOME_MOTOR"), {}),
          profile: m.prefill(profileSet, floatValues, {}),
          gains: m.prefill(params, floatValues, {PARAMS: {kp: 0.25, ki: 0, kd: 0.5}}),
          cascade: m.prefill(cascadeSet, floatValues, {}),
          choices: m.choicesFor(cascadeSet, cascadeSet.params[0], floatValues),
          merged: m.mergeCascade({a: [1, 0, 2]}, {params: {b: [3, 0, 9], bad: [1, "x", 2], short: [1]}}),
        };
        """,
    )
    assert got["groups"] == [
        ["Mission", 8],
        ["Tuning", 7],
        ["Bench", 8],
        ["Maintenance", 6],
    ]  # + CASCADE_TRY, CONFIG_*
    assert got["goIdle"]["warning"] is None and got["goIdle"]["text"].startswith("GO: ")
    assert "not downloaded" in got["goData"]["warning"] and "CONNECTED_W_DATA" in got["goData"]["warning"]
    assert got["goIdleLine"] is True and got["home"] is None
    assert got["profile"]["count"] == {"value": "2", "source": "float"}
    assert got["profile"]["deep_bottom_m"] == {"value": "2.5", "source": "float"}
    assert "hold_s" not in got["profile"]  # the float did not report it, nothing was sent
    assert got["gains"]["kp"] == {"value": "0.25", "source": "last sent"}
    assert got["cascade"]["name"] == {"value": "kp_outer", "source": "float"}
    assert got["cascade"]["value"] == {"value": "0.8", "source": "float"}
    assert got["choices"] == [
        {"value": "kp_outer", "hint": "0…5, now 0.8"},
        {"value": "tau_ms", "hint": "20…2000, now 250"},
    ]
    assert got["merged"] == {"a": [1, 0, 2], "b": [3, 0, 9]}


def test_download_view_counts_to_the_announced_total(page: Page, station: Station) -> None:
    running = {"active": True, "state": "running"}
    cases = [
        {**running, "received": 12, "bytes": 2867, "total": 57, "totalBytes": 13414, "etaS": 9.2},
        {
            "active": False,
            "state": "stored",
            "received": 57,
            "bytes": 13414,
            "total": 57,
            "totalBytes": 13414,
        },
        {**running, "received": 12, "bytes": 2867, "total": None, "totalBytes": None, "etaS": None},
        {**running, "received": 3, "bytes": 700, "total": 40, "totalBytes": 9000, "etaS": 125},
    ]
    views = run_module(page, "download_progress.js", "return arg.map((d) => m.downloadView(d));", cases)
    assert views[0] == {"max": 13414, "value": 2867, "text": "12 / 57 records · 2.8 kB / 13.1 kB · ETA 10 s"}
    assert views[1] == {"max": 13414, "value": 13414, "text": "57 / 57 records · 13.1 kB / 13.1 kB"}
    assert views[2] == {"max": 12, "value": None, "text": "12 records · 2.8 kB"}  # an older float: no total
    assert views[3]["text"].endswith("ETA 2 min 5 s")


def test_judge_model_writes_the_mate_line_and_each_holds_packets(page: Page, station: Station) -> None:
    got = run_module(
        page,
        "judge_model.js",
        """
        const pre = {type: "pre_descent", company_number: "EX01", time: "1:51:42 UTC", pressure_kpa: 101.53,
                     depth_m: -0.02, time_s: 0};
        const rec = (t, d) => ({packet: {company_number: "EX01", time_s: t, pressure_kpa: 120.26, depth_m: d},
                                utc_ms: Date.UTC(2026, 5, 1, 1, 51, 42) + t * 1000});
        const records = [rec(0, 0.5), rec(30, 2.48), rec(35, 2.5)];
        const verdict = {pass: false, requirements: [], profiles: [{profile_id: 1, requirements: [
          {id: "deep_hold", pass: false, detail: "longest run 2", evidence: [{seq: 1}, {seq: 2}]},
          {id: "no_surface_breach", pass: true, detail: "", evidence: []},
        ]}]};
        return {
          pre: m.mateLine(pre),
          rec: m.mateLine(records[1].packet, records[1].utc_ms),
          noUtc: m.mateLine({company_number: "EX01", time_s: 35, pressure_kpa: 1, depth_m: 2}),
          negativeZero: m.mateLine({company_number: "EX01", time_s: 0, pressure_kpa: 101.3, depth_m: -0.004}),
          holds: m.holdsOf(verdict, records),
          checklist: m.checklistOf(verdict).items.map((i) => [i.name, i.pass]),
        };
        """,
    )
    assert got["pre"] == "EX01 1:51:42 UTC 101.5 kPa -0.02 meters"
    assert got["rec"] == "EX01 1:52:12 UTC 120.3 kPa 2.48 meters"
    assert got["noUtc"] == "EX01 t=35 s 1.0 kPa 2.00 meters"
    assert got["negativeZero"] == "EX01 t=0 s 101.3 kPa 0.00 meters"
    assert got["holds"] == [
        {
            "profile": 1,
            "holds": [
                {
                    "id": "deep_hold",
                    "label": "Deep hold",
                    "pass": False,
                    "detail": "longest run 2",
                    "need": 7,
                    "lines": [
                        {"seq": 1, "text": "EX01 1:52:12 UTC 120.3 kPa 2.48 meters"},
                        {"seq": 2, "text": "EX01 1:52:17 UTC 120.3 kPa 2.50 meters"},
                    ],
                }
            ],
        }
    ]
    assert got["checklist"] == [
        ["deep hold: 7 packets at 2.5 m ±0.33 (bottom)", False],
        ["no surface breach / ice contact", True],
    ]
