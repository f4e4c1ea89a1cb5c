"""What a fit hands back: the float-sim scenario for that float, the report (each parameter with its
uncertainty, residual RMS, the proposed controller settings) and a plot of measured vs refitted."""

from __future__ import annotations

import io
import math
import re
from typing import Any

import numpy as np

from .log import GRAVITY
from .model import FitResult
from .tune import command_lines, proposal


def scenario(result: FitResult, name: str, config: list[str] | None = None) -> dict[str, Any]:
    """A scenario `float-sim --scenario` loads: the fitted float, no thermal drift, the sensor's noise
    from the residual; run.setup carries the team's configuration and the tuned controller."""
    p = result.params
    noise_mbar = result.estimates["depth_noise_m"].value * p.water_density_kg_m3 * GRAVITY / 100.0
    return {
        "name": re.sub(r"[^A-Za-z0-9_.-]", "_", name)[:60] or "fitted",
        "hull": {
            "length_m": p.length_m,
            "diameter_m": p.diameter_m,
            "volume_full_m3": p.volume_full_m3,
            "mass_kg": p.mass_kg,
            "compression_m3_per_m": p.compression_m3_per_m,
            "air_volume_m3": p.air_volume_m3,
            "initial_temperature_c": p.water_temperature_c,
        },
        "hydro": {
            "drag_coefficient": p.drag_coefficient,
            "added_mass_coefficient": p.added_mass_coefficient,
            "linear_drag_n_s_per_m": p.linear_drag_n_s_per_m,
        },
        "actuator": {"syringe_volume_m3": p.syringe_volume_m3},
        "water": {
            "density_kg_m3": p.water_density_kg_m3,
            "temperature_c": p.water_temperature_c,
            "reference_temperature_c": p.water_temperature_c,
        },
        "pressure": {"noise_mbar": round(min(max(noise_mbar, 0.016), 5.0), 4)},
        "run": {"setup": list(config or []) + command_lines(proposal(result))},
    }


def report(result: FitResult, geometry: dict[str, Any] | None = None) -> dict[str, Any]:
    """``geometry``: geometry.resolve's account (each input's value and source, what it affects)."""
    return {
        "source": result.source,
        "geometry": geometry,
        "parameters": {k: v.as_dict() for k, v in result.estimates.items()},
        # Near -1 or +1: the log cannot tell the two apart; one is then set by the other (and the prior).
        "correlation": result.correlation,
        "residual_rms_m": result.residual_rms_m,
        "samples": result.samples,
        "windows": result.windows,
        "evaluations": result.iterations,
        "controller": proposal(result),
    }


def plot_png(
    result: FitResult,
    title: str = "",
    twin: dict[str, Any] | None = None,
    truth: list[tuple[float, float]] | None = None,
) -> bytes:
    """Measured vs refitted top depth (each window starts on its fitted state) and the piston; with
    ``twin`` (predict.py) the twin's closed-loop prediction of the whole mission beside them, with
    ``truth`` float-sim's ground truth of the flight (time_s, top_m)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 5.2), dpi=100)
    ax, au = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    t0 = float(result.t_s[0])
    for k in range(result.windows):
        m = result.segment == k
        t = result.t_s[m] - t0
        ax.plot(t, result.measured_top_m[m], ".", color="#1f77b4", ms=3, label="measured" if k == 0 else None)
        ax.plot(
            t,
            result.fitted_top_m[m],
            "-",
            color="#d62728",
            lw=1.3,
            label="refitted plant" if k == 0 else None,
        )
    if truth:
        tt = np.array([p[0] for p in truth]) - t0
        ax.plot(
            tt, [p[1] for p in truth], "-", color="#7f7f7f", lw=0.8, alpha=0.8, label="float-sim ground truth"
        )
    if twin is not None and twin.get("t_s"):
        rms = twin.get("rms_m")
        ax.plot(
            np.asarray(twin["t_s"]) - t0,
            twin["top_m"],
            "--",
            color="#2ca02c",
            lw=1.2,
            label="twin's prediction" + (f" (RMS {rms * 100:.1f} cm)" if rms is not None else ""),
        )
    ax.set_xlim(-15.0, float(result.t_s[-1]) - t0 + 10.0)  # the fitted span (truth goes on at the surface)
    ax.invert_yaxis()
    ax.set_ylabel("top depth (m)")
    e = result.estimates
    ax.set_title(
        title
        or f"fit: neutral {e['neutral_u_1_5m'].value:.3f} ± {e['neutral_u_1_5m'].sigma:.3f} at 1.5 m, "
        f"kb {e['kb_mps2'].value:.4f} ± {e['kb_mps2'].sigma:.4f} m/s², "
        f"drag {e['drag_per_m'].value:.3f} ± {e['drag_per_m'].sigma:.3f} /m, "
        f"RMS {result.residual_rms_m * 1000:.1f} mm",
        fontsize=9,
    )
    ax.legend(loc="lower right", fontsize=8)
    ax.grid(alpha=0.3)
    au.plot(result.t_s - t0, result.u, "-", color="#2ca02c", lw=1)
    au.set_ylabel("syringe u")
    au.set_xlabel("mission time (s)")
    au.grid(alpha=0.3)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()


def text(result: FitResult, geometry: dict[str, Any] | None = None) -> str:
    """The report as a table for a terminal."""
    lines = [f"fit of {result.source}: {result.samples} samples in {result.windows} windows"]
    if geometry is not None:
        lines.append("geometry (what it moves: docs/fit.md):")
        for k, v in geometry["inputs"].items():
            moves = geometry["affects"].get(k, {}).get("moves")
            what = f"moves {', '.join(moves)}" if moves else "only the fit's start" if moves == [] else ""
            lines.append(f"  {k:<12} {v['value']:<9g} {v['unit']:<7} from {v['source']}; {what}".rstrip("; "))
    for k, v in result.estimates.items():
        digits = max(2, 2 - int(math.floor(math.log10(v.sigma)))) if v.sigma > 0 else 4
        lines.append(f"  {k:<24} {v.value:.{digits}f} ± {v.sigma:.{digits}f} {v.unit}")
    lines.append(f"  residual RMS             {result.residual_rms_m * 1000:.2f} mm")
    lines.append("proposed controller settings (CASCADE_SET):")
    for s in proposal(result):
        lines.append(f"  {s['name']:<16} {s['value']:<10g} {s['why']}")
    return "\n".join(lines)
