"""The spreadsheet exports of a mission (docs/judges-and-csv.md): a CSV a team graphs as it opens, one
depth reference per column and an ISO 8601 UTC column (contract ``csv.sheet_columns``), the same with
the judge packets only, and the metadata beside them (float profile, sensor offsets, bands) as JSON so
that no spreadsheet meets a comment line above its header.

The mission CSV (export.py) stays the float's own: the spec's columns in order, as DUMP_LOG prints them.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import asdict, replace
from datetime import UTC, datetime
from typing import Any

from . import contract_gen, mate
from .export import _exact, _safe_cell
from .mission_kind import KIND_LABELS, iso_utc

SHEET_COLUMNS = [c["name"] for c in contract_gen.SHEET_COLUMNS]
_HOLD_NAMES = {"deep_hold": "deep", "shallow_hold": "shallow"}


def rules_for(rules: mate.Rules, profile: dict[str, Any] | None) -> mate.Rules:
    """The verdict's rules with the mission's own hull length (the other end of a one-ended depth)."""
    length = ((profile or {}).get("fields") or {}).get("float_length_m")
    if isinstance(length, int | float) and math.isfinite(length) and length > 0:
        return replace(rules, float_length_m=float(length))
    return rules


def _utc_iso_ms(ms: Any) -> str:
    if not isinstance(ms, int) or isinstance(ms, bool) or ms <= 0:
        return ""
    try:
        at = datetime.fromtimestamp(ms / 1000, UTC)
    except (OverflowError, OSError, ValueError):
        return ""
    return at.isoformat(timespec="milliseconds").replace("+00:00", "Z")


def _metres(exact: Any, value: float) -> Any:
    """The float's own text for a depth it sent, else the derived one to the centimetre like its own."""
    return exact if exact not in (None, "") else f"{value:.2f}"


def _reference(packet: dict[str, Any], exact: dict[str, Any], rules: mate.Rules) -> str:
    """Which end of the float depth_m measures: the float's ``ref`` when its radio frame had room,
    else as the float decides it (depth_m is the bottom's depth exactly when it equals it)."""
    ref = packet.get("ref")
    if ref in ("top", "bottom"):
        return str(ref)
    if exact.get("depth_bottom_m") not in (None, "") and exact.get("depth_m") == exact.get("depth_bottom_m"):
        return "bottom"
    if exact.get("depth_top_m") not in (None, ""):
        return "top"
    return rules.depth_m_reference


def hold_places(verdict: dict[str, Any]) -> dict[int, tuple[str, int]]:
    """seq -> (deep|shallow, 1..7) for the packets a passed hold points out."""
    places: dict[int, tuple[str, int]] = {}
    for p in verdict.get("profiles", []):
        for r in p.get("requirements", []):
            if r.get("id") in _HOLD_NAMES and r.get("pass"):
                for i, e in enumerate(r.get("evidence", []), start=1):
                    places[int(e["seq"])] = (_HOLD_NAMES[r["id"]], i)
    return places


def sheet_rows(
    records: list[dict[str, Any]], verdict: dict[str, Any], rules: mate.Rules, *, judge_only: bool = False
) -> list[list[Any]]:
    """One row per record (or per judge packet) in the contract's sheet columns."""
    places = hold_places(verdict)
    rows = []
    for seq, r in enumerate(records):  # the verdict's evidence seq is the record's place in the list
        packet = r["packet"]
        exact = _exact(r["raw"])
        judge = mate.to_sample(seq, packet, rules) is not None
        if judge_only and not judge:
            continue
        ends = mate.float_ends(packet, rules)
        hold, place = places.get(seq, ("", ""))
        cells = {
            "utc": _utc_iso_ms(r.get("utc_ms")),
            "time_s": exact.get("time_s"),
            "company_number": exact.get("company_number"),
            "profile_id": exact.get("profile_id"),
            "phase": exact.get("phase"),
            "kind": "judge" if judge else exact.get("kind", ""),
            "pressure_kpa": exact.get("pressure_kpa"),
            "depth_top_m": _metres(exact.get("depth_top_m"), ends[0]) if ends else "",
            "depth_bottom_m": _metres(exact.get("depth_bottom_m"), ends[1]) if ends else "",
            "depth_m": exact.get("depth_m"),
            "depth_m_ref": _reference(packet, exact, rules) if exact.get("depth_m") not in (None, "") else "",
            "sensor_depth_m": exact.get("sensor_depth_m"),
            "hold": hold,
            "hold_packet": place,
            "seq": seq,
        }
        rows.append([_safe_cell(cells[c]) for c in SHEET_COLUMNS])
    return rows


def sheet_csv(
    records: list[dict[str, Any]], verdict: dict[str, Any], rules: mate.Rules, *, judge_only: bool = False
) -> str:
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\r\n")  # RFC 4180, like the mission CSV
    writer.writerow(SHEET_COLUMNS)
    writer.writerows(sheet_rows(records, verdict, rules, judge_only=judge_only))
    return out.getvalue()


def _offsets(fields: dict[str, Any], rules: mate.Rules) -> dict[str, Any] | None:
    """The Bar02 port's place in the hull and the MATE bands as the sensor reads them (the rules: the
    team tells the judge the offset and the adjusted ranges before deployment)."""
    length, port = fields.get("float_length_m"), fields.get("port_top_m")
    if not isinstance(length, int | float) or not isinstance(port, int | float):
        return None
    to_bottom = length - port
    tol = rules.tolerance_m

    def band(lo: float, hi: float, shift: float) -> dict[str, float]:
        lo, hi = round(lo, 3), round(hi, 3)
        sensor = {"sensor_lo_m": round(lo + shift, 3), "sensor_hi_m": round(hi + shift, 3)}
        return {"lo_m": lo, "hi_m": hi, **sensor}

    deep = rules.deep_target_bottom_m
    shallow = rules.shallow_target_top_m
    return {
        "float_length_m": length,
        "port_below_top_m": port,
        "port_above_bottom_m": round(to_bottom, 3),
        "port_zero_m": fields.get("port_zero_m"),
        "surface_offset_m": fields.get("surface_offset_m"),
        "deep_band_bottom": band(deep - tol, deep + tol, -to_bottom),
        "deep_band_as_written_bottom": band(*rules.deep_band_as_written_m, -to_bottom),
        "shallow_band_top": band(shallow - tol, shallow + tol, port),
    }


def sheet_metadata(
    mission: dict[str, Any],
    records: list[dict[str, Any]],
    verdict: dict[str, Any],
    rules: mate.Rules,
    kind: str,
    go_at: float | None,
    judged_by: dict[str, Any],
) -> dict[str, Any]:
    """What the CSV's rows do not say: the mission, its float profile, sensor offsets and bands, the
    columns with their units, and the files beside it."""
    mid = mission["id"]
    profile = mission.get("profile") or None
    fields = (profile or {}).get("fields") or {}
    return {
        "format": "float-station/mission-metadata",
        "version": 1,
        "mission": mid,
        "kind": kind,
        "kind_label": KIND_LABELS[kind],
        "go_at_utc": iso_utc(go_at),
        "company_number": fields.get("company") or mission.get("company_number"),
        "complete": mission.get("complete"),
        "record_count": mission.get("record_count"),
        "judge_packets": sum(1 for i, r in enumerate(records) if mate.to_sample(i, r["packet"], rules)),
        "judged": {k: v for k, v in judged_by.items() if k != "verdict"},
        "mate_pass": verdict.get("pass"),
        "float_profile": {"hash": (profile or {}).get("hash"), "fields": fields} if profile else None,
        "sensor": _offsets(fields, rules),
        "rules": asdict(rules),
        "columns": list(contract_gen.SHEET_COLUMNS),
        "files": {
            "sheet_csv": f"/api/v1/missions/{mid}.sheet.csv",
            "judge_csv": f"/api/v1/missions/{mid}.judge.csv",
            "mission_csv": f"/api/v1/missions/{mid}.csv",
            "profile_json": f"/api/v1/missions/{mid}.profile.json",
        },
    }
