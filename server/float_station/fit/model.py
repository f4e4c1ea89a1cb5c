"""The fit: SciPy's least squares over float-sim's plant (plant.py) replaying the recorded piston.

The trace is cut into windows (multiple shooting): each starts from its own depth and velocity (fitted
with the rest), so an unstable, nearly undamped plant never has to be integrated open loop for
minutes. The float's parameters are shared by every window:

  neutral_u_1_5m   syringe position of neutral buoyancy with the top at 1.5 m (sets the mass trim)
  syringe_scale    full-stroke volume over the nominal: the buoyancy authority
  drag_coefficient quadratic drag (axial C_d on the hull's frontal area)
  compression      change of the displaced volume with depth, mL/m (hull compression and trapped air:
                   two hold depths cannot tell them apart, so both are carried by this slope)
  linear_drag      N s/m, the drag that dominates below a few cm/s

Uncertainties are the covariance from the Jacobian at the optimum, scaled by the residual variance;
the report also gives that covariance as correlations between the five: how far the log tells each
parameter apart from the others (C_d against the linear drag is the pair a 3-minute test cannot split:
docs/physics.md §8)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from typing import Any

import numpy as np
from scipy.optimize import least_squares
from scipy.sparse import lil_matrix

from .log import MAX_GAP_S, FitLog, check, usable
from .plant import Plant, PlantParams

WINDOW_S = 10.0
NOISE_M = 0.002  # the depth residual's expected size (Bar02 noise and 1-mm logging): the prior's unit
MIN_WINDOW_SAMPLES = 5
GLOBALS = ("neutral_u_1_5m", "ln_syringe_scale", "ln_drag_coefficient", "compression_ml_per_m", "linear_drag")
LOWER = np.array([-0.3, math.log(0.3), math.log(0.2), -6.0, 0.0])
UPPER = np.array([1.3, math.log(3.0), math.log(5.0), 3.0, 2.0])


@dataclass
class FloatGeometry:
    """What the team knows of its float without a pool: measured, or from the drawings."""

    length_m: float = 0.60
    diameter_m: float = 0.10
    volume_l: float | None = None  # None: a cylinder of length and diameter
    stroke_ml: float = 38.9  # nominal full stroke, both syringes (2 x 60 mL over 35 mm: geometry.py)
    water_kg_m3: float = 997.0
    water_c: float = 25.0
    added_mass_coefficient: float = 0.15  # docs/physics.md's nominal; the fit's authority absorbs the rest

    def volume_m3(self) -> float:
        if self.volume_l is not None:
            return self.volume_l * 1e-3
        return math.pi * self.diameter_m**2 / 4.0 * self.length_m


@dataclass
class Estimate:
    value: float
    sigma: float
    unit: str

    def as_dict(self) -> dict[str, Any]:
        return {"value": self.value, "sigma": self.sigma, "unit": self.unit}


@dataclass
class FitResult:
    params: PlantParams
    estimates: dict[str, Estimate]
    residual_rms_m: float
    samples: int
    windows: int
    t_s: np.ndarray = field(repr=False)
    measured_top_m: np.ndarray = field(repr=False)
    fitted_top_m: np.ndarray = field(repr=False)
    u: np.ndarray = field(repr=False)
    segment: np.ndarray = field(repr=False)
    iterations: int = 0
    source: str = ""
    correlation: dict[str, dict[str, float]] = field(default_factory=dict)  # GLOBALS x GLOBALS


def plant_params(g: np.ndarray, geo: FloatGeometry) -> PlantParams:
    p = PlantParams(
        length_m=geo.length_m,
        diameter_m=geo.diameter_m,
        volume_full_m3=geo.volume_m3(),
        compression_m3_per_m=float(g[3]) * 1e-6,
        air_volume_m3=0.0,
        drag_coefficient=math.exp(g[2]),
        added_mass_coefficient=geo.added_mass_coefficient,
        linear_drag_n_s_per_m=float(g[4]),
        syringe_volume_m3=geo.stroke_ml * 1e-6 * math.exp(g[1]),
        water_density_kg_m3=geo.water_kg_m3,
        water_temperature_c=geo.water_c,
    )
    return replace(p, mass_kg=Plant(p).trim_mass(1.5, float(g[0])))


def windows(log: FitLog, window_s: float = WINDOW_S) -> tuple[np.ndarray, np.ndarray]:
    """Indices of the samples the fit uses and each one's window number."""
    mask = usable(log)
    idx: list[int] = []
    seg: list[int] = []
    k = -1
    start_t = -1e9
    prev = -10
    for i in np.flatnonzero(mask):
        new = i != prev + 1 or log.t_s[i] - log.t_s[prev] > MAX_GAP_S or log.t_s[i] - start_t >= window_s
        if new:
            k += 1
            start_t = log.t_s[i]
        idx.append(int(i))
        seg.append(k)
        prev = int(i)
    idx_a, seg_a = np.array(idx, dtype=int), np.array(seg, dtype=int)
    counts = np.bincount(seg_a) if seg_a.size else np.array([], dtype=int)
    good = counts[seg_a] >= MIN_WINDOW_SAMPLES
    idx_a, seg_a = idx_a[good], seg_a[good]
    _, seg_a = np.unique(seg_a, return_inverse=True)  # renumber 0..K-1
    return idx_a, seg_a.astype(int)


def plant_runs_budget(max_nfev: int = 60) -> int:
    """Plant runs a fit makes at most: each evaluation plus its finite-difference Jacobian (one run per
    global parameter and one for each group of window states)."""
    return max_nfev * (len(GLOBALS) + 3)


def fit(
    log: FitLog,
    geo: FloatGeometry,
    progress: Callable[[int, float], None] | None = None,
    max_nfev: int = 60,
) -> FitResult:
    """Fits the plant to `log`. `progress(plant_runs, cost)` is called as it goes (of plant_runs_budget)."""
    check(log)
    idx, seg = windows(log)
    t, z, u = log.t_s[idx], log.top_m[idx], log.u[idx]
    n_win = int(seg.max()) + 1
    first = np.searchsorted(seg, np.arange(n_win))
    z0 = z[first]
    v0 = np.array([_slope(t, z, seg, k, first[k]) for k in range(n_win)])
    ng = len(GLOBALS)
    g0 = np.array([float(np.median(u)), 0.0, math.log(0.9), -0.3, 0.05])
    x0 = np.concatenate([g0, z0, v0])
    lo = np.concatenate([LOWER, z0 - 0.5, np.full(n_win, -1.0)])
    hi = np.concatenate([UPPER, z0 + 0.5, np.full(n_win, 1.0)])
    x0 = np.clip(x0, lo + 1e-9, hi - 1e-9)
    sparsity = lil_matrix((t.size + 1, ng + 2 * n_win), dtype=int)  # the last row: the prior
    sparsity[: t.size, :ng] = 1
    sparsity[t.size, 4] = 1
    for k in range(n_win):
        rows = np.flatnonzero(seg == k)
        sparsity[rows, ng + k] = 1
        sparsity[rows, ng + n_win + k] = 1
    prior_lin, sigma_lin = linear_drag_prior(geo)
    calls = [0]

    def residuals(x: np.ndarray) -> np.ndarray:
        calls[0] += 1
        params = plant_params(x[:ng], geo)
        sim = Plant(params).simulate(t, u, seg, x[ng : ng + n_win], x[ng + n_win :])
        # A weak prior on the linear drag (docs/physics.md §2.4's range for this hull): over the plan's
        # 0-0.2 m/s it trades off against C_d, and the controller models quadratic drag only.
        r = np.append(sim - z, NOISE_M * (x[4] - prior_lin) / sigma_lin)
        if progress is not None and calls[0] % 5 == 0:
            progress(calls[0], float(np.dot(r, r)))
        return r

    res = least_squares(
        residuals,
        x0,
        bounds=(lo, hi),
        jac_sparsity=sparsity,
        x_scale="jac",
        max_nfev=max_nfev,
        xtol=1e-8,
        ftol=1e-10,
    )
    g = res.x[:ng]
    params = plant_params(g, geo)
    fitted = Plant(params).simulate(t, u, seg, res.x[ng : ng + n_win], res.x[ng + n_win :])
    dof = max(1, t.size - res.x.size)
    rss = float(np.dot(res.fun[:-1], res.fun[:-1]))
    jac = res.jac.toarray() if hasattr(res.jac, "toarray") else np.asarray(res.jac)
    cov = np.linalg.pinv(jac.T @ jac) * rss / dof
    cov_g = cov[:ng, :ng]
    estimates = _estimates(g, cov_g, geo, rss / dof, dof)
    sd = np.sqrt(np.maximum(np.diag(cov_g), 1e-300))
    corr = np.clip(cov_g / np.outer(sd, sd), -1.0, 1.0)
    return FitResult(
        params=params,
        estimates=estimates,
        residual_rms_m=math.sqrt(rss / t.size),
        samples=int(t.size),
        windows=n_win,
        t_s=t,
        measured_top_m=z,
        fitted_top_m=fitted,
        u=u,
        segment=seg,
        iterations=int(res.nfev),
        source=log.source,
        correlation={a: {b: float(corr[i, j]) for j, b in enumerate(GLOBALS)} for i, a in enumerate(GLOBALS)},
    )


def linear_drag_prior(geo: FloatGeometry) -> tuple[float, float]:
    """Mean and spread of docs/physics.md §2.4's linear drag, 0-0.3 N s/m scaled by (D / 0.125 m)^2."""
    scale = (geo.diameter_m / 0.125) ** 2
    return 0.15 * scale, 0.03 * scale


def _slope(t: np.ndarray, z: np.ndarray, seg: np.ndarray, k: int, i0: int) -> float:
    rows = np.flatnonzero(seg == k)[:4]
    if rows.size < 2:
        return 0.0
    return float(np.polyfit(t[rows] - t[i0], z[rows], 1)[0])


def _estimates(
    g: np.ndarray, cov: np.ndarray, geo: FloatGeometry, var: float, dof: int
) -> dict[str, Estimate]:
    def derived(gg: np.ndarray) -> np.ndarray:
        p = plant_params(gg, geo)
        pl = Plant(p)
        return np.array(
            [
                gg[0],
                pl.neutral_u(0.4),
                pl.neutral_u(2.0),
                pl.kb_mps2(),
                pl.drag_per_m(),
                p.syringe_volume_m3 * 1e6,
                p.drag_coefficient,
                gg[3],
                gg[4],
                p.mass_kg,
            ]
        )

    names = (
        ("neutral_u_1_5m", "of travel"),
        ("neutral_u_0_4m", "of travel"),
        ("neutral_u_2_0m", "of travel"),
        ("kb_mps2", "m/s^2"),
        ("drag_per_m", "1/m"),
        ("stroke_ml", "mL"),
        ("drag_coefficient", ""),
        ("compression_ml_per_m", "mL/m"),
        ("linear_drag_n_s_per_m", "N s/m"),
        ("dry_mass_kg", "kg"),
    )
    base = derived(g)
    grad = np.zeros((base.size, g.size))
    for j in range(g.size):
        h = 1e-6 * max(1.0, abs(g[j]))
        gp = g.copy()
        gp[j] += h
        grad[:, j] = (derived(gp) - base) / h
    sig = np.sqrt(np.maximum(np.einsum("ij,jk,ik->i", grad, cov, grad), 0.0))
    out = {n: Estimate(float(v), float(s), unit) for (n, unit), v, s in zip(names, base, sig, strict=True)}
    noise_m = math.sqrt(var)
    out["depth_noise_m"] = Estimate(noise_m, noise_m / math.sqrt(2.0 * dof), "m")  # residual: sensor noise
    return out


def params_dict(p: PlantParams) -> dict[str, float]:
    return asdict(p)
