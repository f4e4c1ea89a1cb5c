"""The dashboard's own logic, run as the browser loads it (ES modules from the station): parameter
validation, the bench-log reader and the mission model behind the judges' plot."""

from __future__ import annotations

from typing import Any

import pytest
from playwright.sync_api import Page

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


def test_bench_log_lines_become_depth_samples(page: Page, station: Station) -> None:
    samples = run_module(
        page,
        "bench_log.js",
        """
        const p = new m.BenchLogParser();
        const lines = ["# PID_STEP kp=0.17 ki=0 kd=0.13 target=1.50",
                       "t_ms,depth_m,target_m,error_m,u_norm,motor_pos",
                       "0,0.10,1.50,1.40,0.3,100", "100,0.12,1.50,1.38,0.3,120", "FLOAT_IDLE", "# done",
                       "200,0.50,1.50,1.00,0.2,90"];
        return lines.map((l) => p.feed(l));
        """,
    )
    assert samples[0]["started"]["name"] == "PID_STEP"
    assert samples[1] is None
    assert [(s["t_s"], s["depth_m"], s["target_m"]) for s in samples[2:4]] == [
        (0, 0.1, 1.5),
        (0.1, 0.12, 1.5),
    ]
    # A line of another kind inside a run is not a sample; after "# done" numbers are not bench data.
    assert samples[4] is None
    assert samples[6] is None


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
