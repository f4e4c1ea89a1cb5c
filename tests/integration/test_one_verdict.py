"""One MATE verdict: the station's (server/float_station/mate.py, on what it downloaded) and
float-sim's (firmware/sim/world/src/packet_judge.cpp, on what its virtual station downloaded) give the
same answer on the same missions, a pass and each kind of failure, and the answer each kind must get.

Each mission is flown once, headless, by the firmware in float-sim's pool; the station's verdict is
computed from ESPB's own serial lines of the download (the transcript), read through the station's
line parser and record shaping, as a download is stored. float-sim judges the same records on their
reported depths (the `records_show_*` and `min_20_packets` requirements) and, apart, on ground truth:
only the former is what the station can see, so only it is compared."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from sim_harness import needs_sim

from float_station import mate, record_shape
from float_station.contract_gen import MATE
from float_station.protocol import DataTotalLine, PacketLine, StopDataLine, parse_line
from float_station.testing import headless_run

pytestmark = [needs_sim, pytest.mark.timeout(300)]

DEEP, SHALLOW, TOL = MATE["deep_target_bottom_m"], MATE["shallow_target_top_m"], MATE["tolerance_m"]


def profile_set(profiles: int = 2, deep: float = DEEP, shallow: float = SHALLOW, hold_s: float = 30) -> str:
    return f"PROFILE_SET {profiles} {deep} {shallow} {TOL} {hold_s} 180 120"


# mission -> (the team's setup before GO, the requirements that must fail; every other one passes)
MISSIONS: dict[str, tuple[list[str], set[str]]] = {
    "the MATE mission": ([], set()),
    "deep hold off the band (bottom at 1.8 m)": (
        [profile_set(deep=1.8)],
        {"1.deep_hold", "2.deep_hold"},
    ),
    "shallow hold off the band (top at 1.2 m)": (
        [profile_set(shallow=1.2)],
        {"1.shallow_hold", "2.shallow_hold"},
    ),
    "one profile flown": ([profile_set(profiles=1)], {"both_profiles", "2.deep_hold", "2.shallow_hold"}),
    "holds too short (20 s: five packets)": (
        [profile_set(hold_s=20)],
        {"1.deep_hold", "1.shallow_hold", "2.deep_hold", "2.shallow_hold"},
    ),
    # The float aims its top at the waterline; the ice keeps it at ~0.25 m, inside the shallow band,
    # for 30 s while it is still "ascending": by the rules (packets, not the float's phase labels)
    # that is a shallow hold. float-sim used to want the float's hold label (the disagreement this
    # test found).
    "shallow target at the waterline, held inside the band by the ice": ([profile_set(shallow=0.0)], set()),
}
PROFILES = (1, 2)


def downloaded(transcript: Path) -> list[dict[str, Any]]:
    """The records of the download as the station stores them: the replay's packets, by seq once."""
    records: list[dict[str, Any]] = []
    seen: set[object] = set()
    replaying = False
    for raw in transcript.read_text(encoding="utf-8").splitlines():
        ts, text = raw.split("\t", 1)
        ev = parse_line(text, float(ts))
        if isinstance(ev, DataTotalLine):
            replaying = True
        elif isinstance(ev, StopDataLine):
            replaying = False
        elif replaying and isinstance(ev, PacketLine):
            shaped = record_shape.shape(ev.packet, ev.text)
            if shaped.packet is not None and shaped.packet.get("seq") not in seen:
                seen.add(shaped.packet.get("seq"))
                records.append(shaped.packet)
    return records


def station_verdict(records: list[dict[str, Any]]) -> dict[str, bool]:
    v = mate.verdict(records)
    out = {r["id"]: r["pass"] for r in v["requirements"]}
    by_profile = {p["profile_id"]: {r["id"]: r["pass"] for r in p["requirements"]} for p in v["profiles"]}
    for k in PROFILES:
        for hold in ("deep_hold", "shallow_hold"):
            out[f"{k}.{hold}"] = by_profile.get(k, {}).get(hold, False)  # a profile not flown holds nothing
    out["pass"] = v["pass"]
    return out


def float_sim_verdict(report: dict[str, Any]) -> dict[str, bool]:
    req = {name: r["pass"] for name, r in report["verdict"]["requirements"].items()}
    out = {"min_packets": req["min_20_packets"]}
    for k in PROFILES:
        out[f"{k}.deep_hold"] = req[f"profile{k}_records_show_deep_hold"]
        out[f"{k}.shallow_hold"] = req[f"profile{k}_records_show_shallow_hold"]
    return out


@pytest.mark.parametrize("mission", list(MISSIONS))
def test_the_station_and_float_sim_give_the_same_mate_verdict(mission: str, tmp_path: Path) -> None:
    setup, failing = MISSIONS[mission]
    scenario = tmp_path / "scenario.json"
    scenario.write_text(json.dumps({"run": {"setup": setup}}))
    transcript = tmp_path / "espb.txt"
    report, _ = headless_run(
        "--scenario", str(scenario), "--csv", "none", "--quiet",
        "--serial-transcript", str(transcript), "--data-dir", str(tmp_path / "sim"),
    )  # fmt: skip
    station = station_verdict(downloaded(transcript))
    sim = float_sim_verdict(report)

    assert {k: station[k] for k in sim} == sim, f"{mission}: station {station} vs float-sim {sim}"
    expected = {k: k not in failing for k in station if k != "pass"}
    assert {k: v for k, v in station.items() if k != "pass"} == expected, mission
    assert station["pass"] == (not failing), mission
