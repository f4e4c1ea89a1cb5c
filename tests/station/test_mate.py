"""The MATE verdict on crafted records: a pass, and each kind of failure with its evidence."""

from __future__ import annotations

import json

import crafted

from float_station.mate import Rules, verdict


def _v(lines: list[str], rules: Rules | None = None) -> dict:
    return verdict([json.loads(x) for x in lines], rules)


def _req(v: dict, rid: str, profile: int | None = None) -> dict:
    reqs = (
        v["requirements"]
        if profile is None
        else next(p for p in v["profiles"] if p["profile_id"] == profile)["requirements"]
    )
    return next(r for r in reqs if r["id"] == rid)


def test_a_good_mission_passes_every_requirement_with_evidence() -> None:
    v = _v(crafted.mission())
    assert v["pass"] is True
    for pid in (1, 2):
        deep = _req(v, "deep_hold", pid)
        assert deep["pass"] and len(deep["evidence"]) == 7
        times = [e["time_s"] for e in deep["evidence"]]
        assert [t - times[0] for t in times] == [0, 5, 10, 15, 20, 25, 30]
        assert all(2.17 <= e["depth_bottom_m"] <= 2.83 for e in deep["evidence"])
        shallow = _req(v, "shallow_hold", pid)
        assert shallow["pass"] and all(0.07 <= e["depth_top_m"] <= 0.73 for e in shallow["evidence"])
        assert _req(v, "no_surface_breach", pid)["pass"]
    assert _req(v, "min_packets")["pass"] and _req(v, "both_profiles")["pass"]


def test_fewer_than_20_packets_fails() -> None:
    lines = crafted.mission()
    p1 = [x for x in lines if json.loads(x)["profile_id"] in (0, 1)]  # 1 + 19
    v = _v(p1[:19] + [x for x in lines if json.loads(x)["profile_id"] == 2][:1])
    r = _req(v, "min_packets")
    assert not r["pass"] and r["detail"] == "19 judge packets (at least 20 required)"
    assert v["pass"] is False
    assert _req(_v(p1 + lines[len(p1) : len(p1) + 1]), "min_packets")["pass"]  # 20 is enough


def test_missing_second_profile_fails() -> None:
    lines = [x for x in crafted.mission() if json.loads(x)["profile_id"] != 2]
    v = _v(lines)
    r = _req(v, "both_profiles")
    assert not r["pass"] and "missing profile(s): 2" in r["detail"]
    assert v["pass"] is False


def test_deep_hold_with_one_packet_out_of_band_fails() -> None:
    deep = [crafted.DEEP_TOP] * 3 + [crafted.DEEP_TOP - 0.40] + [crafted.DEEP_TOP] * 3  # bottom at 2.10 m
    v = _v(crafted.mission(deep=deep))
    r = _req(v, "deep_hold", 2)
    assert not r["pass"] and "longest run 3" in r["detail"]
    assert _req(v, "deep_hold", 1)["pass"] and v["pass"] is False


def test_deep_hold_needs_the_5_s_sequence_not_just_7_packets() -> None:
    lines = crafted.mission()
    # drop the 4th deep-hold packet of profile 2: 6 in band, with a 10-s gap
    p2_deep = [
        i
        for i, x in enumerate(lines)
        if json.loads(x)["profile_id"] == 2 and json.loads(x)["phase"] == "hold_deep"
    ]
    del lines[p2_deep[3]]
    r = _req(_v(lines), "deep_hold", 2)
    assert not r["pass"]


def test_shallow_hold_too_deep_fails() -> None:
    v = _v(crafted.mission(shallow=[0.80] * 7))  # top at 0.80 m: outside 0.40 ± 0.33
    r = _req(v, "shallow_hold", 2)
    assert not r["pass"] and "top of the float within 0.4 m ± 0.33 m" in r["detail"]


def test_surface_breach_fails_with_the_offending_packets() -> None:
    lines = crafted.mission(ascent=[1.4, -0.05, 0.9])
    v = _v(lines)
    r = _req(v, "no_surface_breach", 2)
    assert not r["pass"] and "broke the surface" in r["detail"]
    assert [e["depth_top_m"] for e in r["evidence"]] == [-0.05]
    assert json.loads(lines[r["evidence"][0]["seq"]])["depth_m"] == -0.05  # seq points at the record
    assert _req(v, "no_surface_breach", 1)["pass"]


def test_ice_proximity_fails() -> None:
    v = _v(crafted.mission(ascent=[1.4, 0.03, 0.5]))
    r = _req(v, "no_surface_breach", 2)
    assert not r["pass"] and "toward the ice" in r["detail"]
    assert [e["depth_top_m"] for e in r["evidence"]] == [0.03]


def test_start_at_the_surface_before_descent_is_not_a_breach() -> None:
    lines = crafted.mission()
    lines.insert(1, crafted.record(1, 2.0, 0.02, "descending"))  # still at the waterline, profile 1
    assert _req(_v(lines), "no_surface_breach", 1)["pass"]


def test_explicit_bottom_and_top_keys_win_over_depth_m() -> None:
    lines = [json.loads(x) for x in crafted.mission()]
    for p in lines:
        if p["phase"] == "hold_deep":
            p["depth_bottom_m"] = 1.0  # explicitly too shallow, whatever depth_m says
    v = verdict(lines)
    assert not _req(v, "deep_hold", 1)["pass"]


def test_rules_are_reported_and_configurable() -> None:
    v = _v(crafted.mission(), Rules(min_packets=100))
    assert v["rules"]["min_packets"] == 100 and not _req(v, "min_packets")["pass"]
    assert v["rules"]["deep_target_bottom_m"] == 2.5 and v["rules"]["tolerance_m"] == 0.33


def test_the_deep_band_is_judged_both_ways_the_manual_states_it() -> None:
    # Bottom of the float at 2.20 m for the whole hold: inside 2.5 m +/- 0.33 m (2.17-2.83 m), outside
    # the band as written (2.27-2.83 m).
    shallow_bottom = [2.20 - crafted.FLOAT_LENGTH_M] * 7
    lines = [crafted.record(0, 0.0, 0.10, "deployed")]
    p1, t = crafted.profile(1, 5.0, deep=shallow_bottom)
    p2, _ = crafted.profile(2, t, deep=shallow_bottom)
    lines += p1 + p2
    deep = _req(_v(lines), "deep_hold", 1)
    assert deep["pass"] and deep["judged_on"] == "plus_minus"
    assert {b["name"]: (b["lo_m"], b["hi_m"], b["pass"]) for b in deep["bands"]} == {
        "plus_minus": (2.17, 2.83, True),
        "as_written": (2.27, 2.83, False),
    }
    assert "within 2.5 m ± 0.33 m (as written 2.27-2.83 m: fail)" in deep["detail"]
    strict = _v(lines, Rules(deep_band="as_written"))
    deep = _req(strict, "deep_hold", 1)
    assert not deep["pass"] and deep["judged_on"] == "as_written" and not strict["pass"]
    assert "the band as written (2.27-2.83 m)" in deep["detail"] and "2.17-2.83 m: pass)" in deep["detail"]
