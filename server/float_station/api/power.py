"""DOC-004 power figures: the float's POWER_TEST runs (power.py). POST /api/v1/commands/POWER_TEST
starts one; the figures arrive as signals and are stored when it ends."""

from __future__ import annotations

from fastapi import APIRouter, Query

from ..power import figures
from ..schemas import PowerFigures
from .deps import StationDep

router = APIRouter(tags=["float"])


@router.get(
    "/float/power", summary="DOC-004's power table: the latest completed POWER_TEST and the latest runs"
)
def power(
    station: StationDep, limit: int = Query(20, ge=1, le=200, description="runs to list")
) -> PowerFigures:
    return PowerFigures.model_validate(figures(station.store, limit))
