"""The MATE verdict (Task 4.1) on a downloaded mission, per profile and per requirement, with evidence.

Requirements checked (the numbers are the contract's ``mate`` rules, contract/float_contract.json):
- min_packets: at least 20 judge packets in the download;
- both_profiles: profile 1 and profile 2 each have packets;
- per profile, deep_hold: 7 sequential packets (0, 5, ..., 30 s) with the bottom of the float within
  2.5 m +/- 0.33 m. The 2026 manual states this band two ways: 2.27-2.83 m as written, 2.17-2.83 m
  from +/- 0.33 m (and its own sensor-offset example). The verdict judges each hold on both, and says
  which one its pass/fail is on (``Rules.deep_band``: ``plus_minus`` by default, ``as_written``);
- per profile, shallow_hold: 7 sequential packets with the top of the float within 0.40 m +/- 0.33 m;
- per profile, no_surface_breach: once submerged and until the shallow hold is done, the top of the
  float never breaks the surface (top < 0 m) nor rises above the shallow band toward the ice
  (top < 0.40 - 0.33 m).

Evidence is the packets' ``seq`` (order in the download), ``time_s`` and depths, so the dashboard can
mark them on the plot.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

from .contract_gen import MATE
from .protocol import JUDGE_KIND

# Phases that are not part of a vertical profile (events, live snapshots, surfacing for recovery).
_NON_PROFILE_WORDS = ("deployed", "live", "surface", "recover", "rest", ":")


@dataclass(frozen=True)
class Rules:
    """The MATE rules (the contract's ``mate`` section) and how the station reads packets."""

    min_packets: int = MATE["min_packets"]
    profiles: tuple[int, ...] = tuple(range(1, MATE["profiles"] + 1))
    deep_target_bottom_m: float = MATE["deep_target_bottom_m"]
    shallow_target_top_m: float = MATE["shallow_target_top_m"]
    tolerance_m: float = MATE["tolerance_m"]
    hold_packets: int = MATE["hold_packets"]  # 0, 5, ..., 30 s
    packet_period_s: float = float(MATE["packet_period_s"])
    period_slack_s: float = MATE["period_slack_s"]
    # The deep band as the manual's text writes it (the other reading is target +/- tolerance).
    deep_band_as_written_m: tuple[float, float] = (
        MATE["deep_band_as_written_lo_m"],
        MATE["deep_band_as_written_hi_m"],
    )
    deep_band: str = "plus_minus"  # the reading pass/fail is judged on: plus_minus | as_written
    # Converts between top and bottom reference when a packet carries only ``depth_m``.
    float_length_m: float = 0.60
    depth_m_reference: str = "top"  # what ``depth_m`` measures when no explicit *_top_m/_bottom_m


@dataclass(frozen=True)
class Sample:
    seq: int
    profile_id: int
    time_s: float
    top_m: float
    bottom_m: float
    phase: str

    def evidence(self) -> dict[str, Any]:
        return {
            "seq": self.seq,
            "time_s": self.time_s,
            "depth_top_m": round(self.top_m, 3),
            "depth_bottom_m": round(self.bottom_m, 3),
            "phase": self.phase,
        }


def _num(v: Any) -> float | None:
    """A number, or None when missing, not a number or not finite (a bad value counts as missing)."""
    if isinstance(v, bool):
        return None
    try:
        x = float(v)
    except (TypeError, ValueError, OverflowError):
        return None
    return x if math.isfinite(x) else None


def to_sample(seq: int, packet: dict[str, Any], rules: Rules) -> Sample | None:
    """A judge packet as a Sample, or None for packets that are not profile data."""
    phase = str(packet.get("phase", ""))
    profile = _num(packet.get("profile_id"))
    t = _num(packet.get("time_s"))
    if profile is None or t is None or profile < 1:
        return None
    if "kind" in packet:  # the firmware labels its rows: only the 5-s judge packets count
        if packet["kind"] != JUDGE_KIND:
            return None
    elif any(w in phase for w in _NON_PROFILE_WORDS):
        return None
    ends = float_ends(packet, rules)
    return None if ends is None else Sample(seq, int(profile), t, ends[0], ends[1], phase)


def float_ends(packet: dict[str, Any], rules: Rules) -> tuple[float, float] | None:
    """(top, bottom) of the float for any packet: its explicit depths, else ``depth_m`` at the end
    ``ref`` names and the other end one float length away; None without any depth."""
    top = _num(packet.get("depth_top_m"))
    bottom = _num(packet.get("depth_bottom_m"))
    depth = _num(packet.get("depth_m"))
    if top is None and bottom is None:
        if depth is None:
            return None
        if packet.get("ref", rules.depth_m_reference) == "bottom":
            bottom = depth
        else:
            top = depth
    if top is None:
        top = bottom - rules.float_length_m  # type: ignore[operator]
    if bottom is None:
        bottom = top + rules.float_length_m
    return top, bottom


def _hold_run(samples: list[Sample], in_band: Any, rules: Rules) -> tuple[list[Sample], list[Sample]]:
    """First run of ``hold_packets`` packets at 0, 5, ..., 30 s all in band; else ([], best partial)."""
    best: list[Sample] = []
    for i, first in enumerate(samples):
        if not in_band(first):
            continue
        run = [first]
        j = i + 1
        while len(run) < rules.hold_packets and j < len(samples):
            target = first.time_s + rules.packet_period_s * len(run)
            s = samples[j]
            if s.time_s < target - rules.period_slack_s:
                j += 1
                continue
            if abs(s.time_s - target) > rules.period_slack_s or not in_band(s):
                break
            run.append(s)
            j += 1
        if len(run) == rules.hold_packets:
            return run, run
        if len(run) > len(best):
            best = run
    return [], best


def _req(rid: str, ok: bool, detail: str, evidence: list[Sample]) -> dict[str, Any]:
    return {"id": rid, "pass": ok, "detail": detail, "evidence": [s.evidence() for s in evidence]}


def _span(run: list[Sample]) -> str:
    return f"t={run[0].time_s:g}..{run[-1].time_s:g} s" if run else "none"


def _judge_profile(pid: int, samples: list[Sample], rules: Rules) -> dict[str, Any]:
    tol = rules.tolerance_m
    deep_lo, deep_hi = rules.deep_target_bottom_m - tol, rules.deep_target_bottom_m + tol
    shal_lo, shal_hi = rules.shallow_target_top_m - tol, rules.shallow_target_top_m + tol
    n = rules.hold_packets
    reqs = []

    bands = {
        "plus_minus": (deep_lo, deep_hi, f"{rules.deep_target_bottom_m:g} m ± {tol:g} m"),
        "as_written": (*rules.deep_band_as_written_m, "as written"),
    }
    runs = {
        name: _hold_run(samples, lambda s, lo=lo, hi=hi: lo <= s.bottom_m <= hi, rules)
        for name, (lo, hi, _) in bands.items()
    }
    judged = rules.deep_band if rules.deep_band in bands else "plus_minus"
    deep, deep_best = runs[judged]
    lo, hi, words = bands[judged]
    band = "bottom of the float within " + (
        f"the band as written ({lo:.2f}-{hi:.2f} m)" if judged == "as_written" else words
    )
    other = next(k for k in bands if k != judged)
    olo, ohi, owords = bands[other]
    also = f" ({owords} {olo:.2f}-{ohi:.2f} m: {'pass' if runs[other][0] else 'fail'})"
    deep_req = _req(
        "deep_hold",
        bool(deep),
        (
            f"{n} sequential packets {_span(deep)} with {band}"
            if deep
            else f"no {n} sequential packets with {band}; longest run {len(deep_best)} ({_span(deep_best)})"
        )
        + also,
        deep or deep_best,
    )
    deep_req["judged_on"] = judged
    deep_req["bands"] = [
        {"name": k, "label": w, "lo_m": round(b_lo, 3), "hi_m": round(b_hi, 3), "pass": bool(runs[k][0])}
        for k, (b_lo, b_hi, w) in bands.items()
    ]
    reqs.append(deep_req)

    after_deep = [s for s in samples if not deep or s.seq > deep[-1].seq]
    shallow, shal_best = _hold_run(after_deep, lambda s: shal_lo <= s.top_m <= shal_hi, rules)
    band = f"top of the float within {rules.shallow_target_top_m:g} m ± {tol:g} m"
    reqs.append(
        _req(
            "shallow_hold",
            bool(shallow),
            f"{n} sequential packets {_span(shallow)} with {band}"
            if shallow
            else f"no {n} sequential packets after the deep hold with {band}; longest run "
            f"{len(shal_best)} ({_span(shal_best)})",
            shallow or shal_best,
        )
    )

    # From the first packet below the shallow band's top edge to the end of the shallow hold.
    start = next((i for i, s in enumerate(samples) if s.top_m >= shal_lo), len(samples))
    end_seq = shallow[-1].seq if shallow else samples[-1].seq
    window = [s for s in samples[start:] if s.seq <= end_seq]
    breaches = [s for s in window if s.top_m < 0.0]
    near_ice = [s for s in window if 0.0 <= s.top_m < shal_lo]
    if breaches:
        detail = f"top of the float broke the surface (top < 0 m) in {len(breaches)} packet(s)"
    elif near_ice:
        detail = (
            f"top of the float rose above {shal_lo:g} m (toward the ice, outside "
            f"{rules.shallow_target_top_m:.2f} m ± {tol:g} m)"
            f" in {len(near_ice)} packet(s)"
        )
    else:
        detail = f"stayed submerged below {shal_lo:g} m (top) from the descent to the end of the shallow hold"
    reqs.append(_req("no_surface_breach", not breaches and not near_ice, detail, breaches + near_ice))

    return {
        "profile_id": pid,
        "pass": all(r["pass"] for r in reqs),
        "packets": len(samples),
        "requirements": reqs,
    }


def verdict(packets: list[dict[str, Any]], rules: Rules | None = None) -> dict[str, Any]:
    """``packets``: the mission's records in download order (the parsed JSON objects)."""
    rules = rules or Rules()
    samples = [s for i, p in enumerate(packets) if (s := to_sample(i, p, rules)) is not None]
    by_profile: dict[int, list[Sample]] = {}
    for s in samples:
        by_profile.setdefault(s.profile_id, []).append(s)

    reqs = [
        _req(
            "min_packets",
            len(samples) >= rules.min_packets,
            f"{len(samples)} judge packets (at least {rules.min_packets} required)",
            [],
        )
    ]
    missing = [p for p in rules.profiles if p not in by_profile]
    reqs.append(
        _req(
            "both_profiles",
            not missing,
            "profiles " + ", ".join(map(str, rules.profiles)) + " present"
            if not missing
            else "missing profile(s): " + ", ".join(map(str, missing)),
            [],
        )
    )
    profiles = [_judge_profile(pid, ss, rules) for pid, ss in sorted(by_profile.items()) if ss]
    ok = all(r["pass"] for r in reqs) and all(
        p["pass"] for p in profiles if p["profile_id"] in rules.profiles
    )
    return {"pass": ok, "requirements": reqs, "profiles": profiles, "rules": asdict(rules)}
