"""The trace a fit needs: time, top depth and piston position, from a mission CSV (the station's
export, the float's flash CSV or ESPA's DUMP_LOG, which adds the 1-Hz sample rows), a stored mission's
flash log fetched over the radio (LOG_FETCH, the samples included) or its records. Bad or thin logs
get an error that says what the fit needs."""

from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

GRAVITY = 9.80665
MIN_SAMPLES = 60  # a minute of 1-Hz samples below the surface
MAX_GAP_S = 2.5  # longer gaps split the trace (a download leaves 5-s judge packets only)
MIN_SUBMERGED_TOP_M = 0.03  # shallower, the hull may pierce the waterline (waves, a drop in the data)
MIN_U_SPAN = 0.10  # the syringe must move over at least this much of its travel
NEEDS = (
    "the fit needs a continuous trace of depth and syringe position at 1 Hz or faster: at least "
    f"{MIN_SAMPLES} samples with the float's top deeper than {MIN_SUBMERGED_TOP_M} m and the syringe moving "
    f"over at least {MIN_U_SPAN:.2f} of its travel, e.g. the fitting test plan's mission "
    "(PROFILE_SET + GO) with its whole flash log fetched over the radio (POST /missions/{id}/flash-log, "
    "LOG_FETCH; the mission's download leaves out the 1-Hz sample rows) or dumped with DUMP_LOG on "
    "ESPA's USB console"
)


class FitDataError(ValueError):
    """The log cannot be fitted; the message says what is missing and what the fit needs."""


@dataclass
class FitLog:
    t_s: np.ndarray  # seconds, increasing
    top_m: np.ndarray  # depth of the float's top, positive down
    u: np.ndarray  # syringe fill fraction the float believed (0 empty, 1 full)
    source: str

    @property
    def duration_s(self) -> float:
        return float(self.t_s[-1] - self.t_s[0]) if self.t_s.size else 0.0


def _num(row: dict[str, Any], key: str) -> float | None:
    v = row.get(key)
    if v is None or v == "":
        return None
    try:
        x = float(v)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


def from_rows(rows: list[dict[str, Any]], source: str, water_kg_m3: float = 997.0) -> FitLog:
    """Rows with time_s, syringe_u and a depth (depth_top_m, or depth_m with ref=top); pressure_kpa,
    when present, refines the depth to the Bar02's 0.01 kPa (1 mm) instead of the CSV's 1 cm."""
    pts: list[tuple[float, float, float, float | None]] = []
    for row in rows:
        t, u = _num(row, "time_s"), _num(row, "syringe_u")
        top = _num(row, "depth_top_m")
        if top is None and row.get("ref") == "top":
            top = _num(row, "depth_m")
        if t is None or u is None or top is None or str(row.get("kind", "")) == "pre_descent":
            continue
        pts.append((t, top, u, _num(row, "pressure_kpa")))
    if not pts:
        raise FitDataError(f"{source}: no rows with time_s, syringe_u and depth_top_m; {NEEDS}")
    pts.sort(key=lambda p: p[0])
    times = np.array([p[0] for p in pts])
    # an event row at a sample's time: keep the first
    keep = np.concatenate((np.array([True]), np.diff(times) > 1e-6))
    pts = [p for p, k in zip(pts, keep, strict=True) if k]
    times = np.array([p[0] for p in pts])
    tops = np.array([p[1] for p in pts])
    us = np.array([p[2] for p in pts])
    kpa = [p[3] for p in pts]
    if all(k is not None for k in kpa):
        # Depth from pressure (1 mm) aligned on the 1-cm depth column by its mean offset.
        from_p = np.array(kpa, dtype=float) * 1000.0 / (water_kg_m3 * GRAVITY)
        tops = from_p + float(np.mean(tops - from_p))
    return FitLog(times, tops, us, source)


def from_csv_text(text: str, source: str, water_kg_m3: float = 997.0) -> FitLog:
    reader = csv.DictReader(io.StringIO(text))
    if not reader.fieldnames or "time_s" not in reader.fieldnames:
        raise FitDataError(
            f"{source}: not a mission CSV (no time_s column; expected the station's export, the float's "
            f"flash CSV or DUMP_LOG output); {NEEDS}"
        )
    try:
        rows = list(reader)
    except csv.Error as exc:  # e.g. a lone carriage return inside a field: no CSV any export writes
        raise FitDataError(f"{source}: not a readable CSV (line {reader.line_num}: {exc}); {NEEDS}") from exc
    return from_rows(rows, source, water_kg_m3)


def from_records(records: list[dict[str, Any]], source: str, water_kg_m3: float = 997.0) -> FitLog:
    """A stored mission's records (their raw JSON packets)."""
    rows = []
    for r in records:
        try:
            obj = json.loads(r["raw"])
        except (KeyError, TypeError, ValueError):
            continue
        if isinstance(obj, dict):
            rows.append(obj)
    return from_rows(rows, source, water_kg_m3)


def usable(log: FitLog) -> np.ndarray:
    """Mask of samples the fit uses: below the surface layer."""
    return log.top_m > MIN_SUBMERGED_TOP_M


def check(log: FitLog) -> None:
    """Raises FitDataError unless the log can identify the parameters."""
    mask = usable(log)
    n = int(mask.sum())
    dense = np.diff(log.t_s) <= MAX_GAP_S
    n_dense = int(np.sum(dense & mask[1:] & mask[:-1]))
    if n_dense < MIN_SAMPLES:
        raise FitDataError(
            f"{log.source}: {log.t_s.size} rows over {log.duration_s:.0f} s, {n} below "
            f"{MIN_SUBMERGED_TOP_M} m, {n_dense} of them at 1 Hz or faster; {NEEDS}"
        )
    span = float(np.ptp(log.u[mask]))
    if span < MIN_U_SPAN:
        raise FitDataError(
            f"{log.source}: the syringe moved over {span:.3f} of its travel while submerged; {NEEDS}"
        )
