"""Crafted mission records (JSON lines as ESPA replays them) for MATE verdict and mission tests."""

from __future__ import annotations

FLOAT_LENGTH_M = 0.60


def record(profile: int, t: float, top: float, phase: str, company: str = "EX01") -> str:
    """One replay packet; ``top`` is the depth of the top of the float (``depth_m``)."""
    return (
        f'{{"company_number":"{company}","profile_id":{profile},"time_s":{t:.2f},'
        f'"pressure_kpa":{101.33 + 9.777 * (top + 0.02):.2f},"depth_m":{top:.2f},"phase":"{phase}",'
        f'"sensor_depth_m":{top + 0.02:.2f}}}'
    )


DEEP_TOP = 2.50 - FLOAT_LENGTH_M  # bottom of the float at 2.5 m


def profile(
    pid: int,
    t0: float,
    *,
    deep: list[float] | None = None,
    shallow: list[float] | None = None,
    descent: list[float] | None = None,
    ascent: list[float] | None = None,
) -> tuple[list[str], float]:
    """A profile from ``t0`` at 5-s packets: descent, deep hold (7), ascent, shallow hold (7)."""
    descent = descent if descent is not None else [0.5, 1.0, 1.5]
    deep = deep if deep is not None else [DEEP_TOP + d for d in (0.05, -0.04, 0.02, 0.0, -0.03, 0.06, 0.01)]
    ascent = ascent if ascent is not None else [1.4, 0.9]
    shallow = (
        shallow if shallow is not None else [0.40 + d for d in (0.05, 0.02, -0.03, 0.0, 0.04, -0.05, 0.01)]
    )
    out, t = [], t0
    for phase, depths in (
        ("descending", descent),
        ("hold_deep", deep),
        ("ascending", ascent),
        ("hold_shallow", shallow),
    ):
        for d in depths:
            out.append(record(pid, t, d, phase))
            t += 5.0
    return out, t


def mission(**overrides: list[float]) -> list[str]:
    """A passing two-profile mission: the pre-descent packet, then profiles 1 and 2."""
    lines = [record(0, 0.0, 0.10, "deployed")]
    p1, t = profile(1, 5.0)
    p2, _ = profile(2, t, **overrides)
    return lines + p1 + p2
