"""The automatic download's switch (auto_download.py): on by default, off for a team that downloads
by hand. Changing it needs command rights (a write) and is journaled in the station's log. Async:
the switch starts the download loop on the event loop."""

from __future__ import annotations

from fastapi import APIRouter, Request
from pydantic import BaseModel, ConfigDict, Field

from ..schemas import AutoDownloadState
from .deps import StationDep

router = APIRouter(tags=["missions"])


class AutoDownloadSwitch(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)
    enabled: bool = Field(description="true: download a mission's data by itself once the float is back")


@router.get("/auto-download", summary="Whether the station downloads a mission by itself; what it does")
async def get_auto_download(station: StationDep) -> AutoDownloadState:
    return AutoDownloadState.model_validate(station.auto_download.as_dict())


@router.put("/auto-download", summary="Switch the automatic download on or off (journaled)")
async def put_auto_download(
    station: StationDep, body: AutoDownloadSwitch, request: Request
) -> AutoDownloadState:
    who = f"a request from {request.client.host}" if request.client else "a request"
    return AutoDownloadState.model_validate(station.auto_download.set_enabled(body.enabled, who))
