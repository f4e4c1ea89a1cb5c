"""What a fit hands back: the float-sim scenario for that float, the report (each parameter with its
uncertainty, residual RMS, the proposed controller settings) and a plot of measured vs refitted."""

from __future__ import annotations

import io
import math
import re
from typing import Any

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


def report(result: FitResult) -> dict[str, Any]:
    return {
        "source": result.source,
        "parameters": {k: v.as_dict() for k, v in result.estimates.items()},
        "residual_rms_m": result.residual_rms_m,
        "samples": result.samples,
        "windows": result.windows,
        "evaluations": result.iterations,
        "controller": proposal(result),
    }


def plot_png(result: FitResult, title: str = "") -> bytes:
    """Measured vs refitted top depth (each window starts on its fitted state) and the piston."""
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


def text(result: FitResult) -> str:
    """The report as a table for a terminal."""
    lines = [f"fit of {result.source}: {result.samples} samples in {result.windows} windows"]
    for k, v in result.estimates.items():
        digits = max(2, 2 - int(math.floor(math.log10(v.sigma)))) if v.sigma > 0 else 4
        lines.append(f"  {k:<24} {v.value:.{digits}f} ± {v.sigma:.{digits}f} {v.unit}")
    lines.append(f"  residual RMS             {result.residual_rms_m * 1000:.2f} mm")
    lines.append("proposed controller settings (CASCADE_SET):")
    for s in proposal(result):
        lines.append(f"  {s['name']:<16} {s['value']:<10g} {s['why']}")
    return "\n".join(lines)
