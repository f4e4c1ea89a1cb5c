"""How well a fitted twin predicts a log it was not fitted on: the recorded piston replayed through
the fitted plant in 30-s windows, each started from the log's own depth and velocity (no fitting)."""

from __future__ import annotations

import math

import numpy as np

from . import model
from .log import FitLog
from .plant import Plant, PlantParams

PREDICT_WINDOW_S = 30.0


def prediction_rms(params: PlantParams, log: FitLog) -> tuple[float, int]:
    """RMS of predicted minus logged top depth, and the number of samples compared."""
    idx, seg = model.windows(log, PREDICT_WINDOW_S)
    if idx.size == 0:
        return math.nan, 0
    t, z, u = log.t_s[idx], log.top_m[idx], log.u[idx]
    n_win = int(seg.max()) + 1
    first = np.searchsorted(seg, np.arange(n_win))
    v0 = np.zeros(n_win)
    for k in range(n_win):
        rows = np.flatnonzero(seg == k)[:3]
        v0[k] = float(np.polyfit(t[rows] - t[rows[0]], z[rows], 1)[0]) if rows.size >= 2 else 0.0
    pred = Plant(params).simulate(t, u, seg, z[first], v0)
    return float(np.sqrt(np.mean((pred - z) ** 2))), int(t.size)


def closed_loop_rms(
    truth_csv: str, twin_csv: str, truth_start_s: float, twin_start_s: float, end_s: float
) -> float:
    """RMS between two float-sim ground-truth traces (true_top_m) of the same mission flown by the same
    firmware, aligned on their mission starts, over [0, end_s] of mission time."""
    a = _trace(truth_csv, truth_start_s)
    b = _trace(twin_csv, twin_start_s)
    end = min(a[0][-1], b[0][-1], end_s)
    grid = np.arange(0.0, end, 0.1)
    za = np.interp(grid, a[0], a[1])
    zb = np.interp(grid, b[0], b[1])
    return float(np.sqrt(np.mean((za - zb) ** 2)))


def _trace(text: str, start_s: float) -> tuple[np.ndarray, np.ndarray]:
    import csv
    import io

    rows = [r for r in csv.DictReader(io.StringIO(text)) if float(r["t_s"]) >= start_s]
    t = np.array([float(r["t_s"]) - start_s for r in rows])
    z = np.array([float(r["true_top_m"]) for r in rows])
    return t, z
