"""ctypes binding to libfloat_plant.so: float-sim's own plant (firmware/lib/pool_model) behind a C API
(firmware/sim/fit/plant_capi.h). The fit never re-implements the physics; it replays piston traces
through this library."""

from __future__ import annotations

import ctypes
import os
from dataclasses import asdict, dataclass, fields
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

ABI = 1
REPO = Path(__file__).resolve().parents[3]


class FitSetupError(RuntimeError):
    """The plant library is missing or does not match this station."""


@dataclass
class PlantParams:
    """fs_plant_params, field for field (same order)."""

    length_m: float = 0.60
    diameter_m: float = 0.10
    volume_full_m3: float = 4.70e-3
    mass_kg: float = 4.707
    compression_m3_per_m: float = -0.3e-6
    air_volume_m3: float = 0.0
    drag_coefficient: float = 0.9
    added_mass_coefficient: float = 0.15
    linear_drag_n_s_per_m: float = 0.0
    syringe_volume_m3: float = 38.9e-6
    water_density_kg_m3: float = 997.0
    water_temperature_c: float = 25.0
    atmosphere_mbar: float = 1013.25
    pool_depth_m: float = 100.0  # no floor unless the log says where it is


def params_of_scenario(sc: dict[str, Any]) -> PlantParams:
    """The plant parameters of a float-sim scenario (scenarioToJson's shape, e.g. a run's report), at
    thermal equilibrium (the hull at the water's temperature)."""
    h, y, a, w = sc["hull"], sc["hydro"], sc["actuator"], sc["water"]
    rho = w["density_kg_m3"]
    if not rho > 0:  # params.cpp: fresh 997.07 or salt 1023.3 kg/m^3 at 25 C, -0.256 per K
        rho = (1023.3 if w.get("kind") == "salt" else 997.07) + w["density_per_k"] * (
            w["temperature_c"] - 25.0
        )
    return PlantParams(
        length_m=h["length_m"],
        diameter_m=h["diameter_m"],
        volume_full_m3=h["volume_full_m3"],
        mass_kg=h["mass_kg"],
        compression_m3_per_m=h["compression_m3_per_m"],
        air_volume_m3=h["air_volume_m3"],
        drag_coefficient=y["drag_coefficient"],
        added_mass_coefficient=y["added_mass_coefficient"],
        linear_drag_n_s_per_m=y["linear_drag_n_s_per_m"],
        syringe_volume_m3=a["syringe_volume_m3"],
        water_density_kg_m3=rho,
        water_temperature_c=w["temperature_c"],
        atmosphere_mbar=w["atmosphere_mbar"],
    )


class _CParams(ctypes.Structure):
    _fields_ = [(f.name, ctypes.c_double) for f in fields(PlantParams)]


def library_path() -> Path:
    env = os.environ.get("FLOAT_PLANT_LIB")
    if env:
        return Path(env)
    sim = os.environ.get("FLOAT_SIM")
    if sim:
        return Path(sim).parent / "libfloat_plant.so"
    return REPO / "build" / "libfloat_plant.so"


@lru_cache(maxsize=4)
def _load(path: str) -> ctypes.CDLL:
    if not Path(path).is_file():
        raise FitSetupError(
            f"float-sim's plant library not found at {path}: run `make build` (or set FLOAT_PLANT_LIB)"
        )
    lib = ctypes.CDLL(path)
    lib.fs_plant_abi.restype = ctypes.c_int
    if lib.fs_plant_abi() != ABI:
        raise FitSetupError(f"{path} has plant ABI {lib.fs_plant_abi()}, this station expects {ABI}: rebuild")
    dbl = ctypes.POINTER(ctypes.c_double)
    lib.fs_plant_simulate.restype = ctypes.c_int
    lib.fs_plant_simulate.argtypes = [
        ctypes.POINTER(_CParams),
        ctypes.c_double,
        ctypes.c_size_t,
        dbl,
        dbl,
        ctypes.POINTER(ctypes.c_int),
        ctypes.c_size_t,
        dbl,
        dbl,
        dbl,
        dbl,
    ]
    for name in ("fs_plant_neutral_u", "fs_plant_trim_mass"):
        getattr(lib, name).restype = ctypes.c_double
    lib.fs_plant_neutral_u.argtypes = [ctypes.POINTER(_CParams), ctypes.c_double]
    lib.fs_plant_trim_mass.argtypes = [ctypes.POINTER(_CParams), ctypes.c_double, ctypes.c_double]
    for name in ("fs_plant_kb_mps2", "fs_plant_drag_per_m"):
        getattr(lib, name).restype = ctypes.c_double
        getattr(lib, name).argtypes = [ctypes.POINTER(_CParams)]
    return lib


class Plant:
    """float-sim's plant for one parameter set."""

    def __init__(self, params: PlantParams, lib: Path | None = None) -> None:
        self.params = params
        self._lib = _load(str(lib or library_path()))
        self._c = _CParams(**asdict(params))

    def simulate(
        self,
        t_s: np.ndarray,
        u: np.ndarray,
        segment: np.ndarray,
        z0_top: np.ndarray,
        v0: np.ndarray,
        dt_s: float = 0.002,
        velocity: np.ndarray | None = None,
    ) -> np.ndarray:
        """Top depth at every sample, each segment started from its (z0, v0) (plant_capi.h); the
        velocity too, into `velocity` (same size as t_s), when it is given."""
        t = np.ascontiguousarray(t_s, dtype=np.float64)
        uu = np.ascontiguousarray(u, dtype=np.float64)
        seg = np.ascontiguousarray(segment, dtype=np.intc)
        z0 = np.ascontiguousarray(z0_top, dtype=np.float64)
        vv = np.ascontiguousarray(v0, dtype=np.float64)
        out = np.empty_like(t)
        dbl = ctypes.POINTER(ctypes.c_double)
        if velocity is not None and (velocity.size != t.size or velocity.dtype != np.float64):
            raise ValueError("velocity must be a float64 array of the samples' size")
        rc = self._lib.fs_plant_simulate(
            ctypes.byref(self._c),
            dt_s,
            t.size,
            t.ctypes.data_as(dbl),
            uu.ctypes.data_as(dbl),
            seg.ctypes.data_as(ctypes.POINTER(ctypes.c_int)),
            z0.size,
            z0.ctypes.data_as(dbl),
            vv.ctypes.data_as(dbl),
            out.ctypes.data_as(dbl),
            velocity.ctypes.data_as(dbl) if velocity is not None else None,
        )
        if rc != 0:
            raise ValueError("plant simulation refused its input (time not increasing or bad parameters)")
        return out

    def neutral_u(self, top_depth_m: float) -> float:
        return float(self._lib.fs_plant_neutral_u(ctypes.byref(self._c), top_depth_m))

    def trim_mass(self, top_depth_m: float, u: float) -> float:
        return float(self._lib.fs_plant_trim_mass(ctypes.byref(self._c), top_depth_m, u))

    def kb_mps2(self) -> float:
        return float(self._lib.fs_plant_kb_mps2(ctypes.byref(self._c)))

    def drag_per_m(self) -> float:
        return float(self._lib.fs_plant_drag_per_m(ctypes.byref(self._c)))
