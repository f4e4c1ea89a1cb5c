"""Errors the routes turn into HTTP statuses, with a message saying what was wrong."""

from __future__ import annotations

from typing import Any


class StationError(Exception):
    """An error a route turns into an HTTP status with ``detail``."""

    status_code = 500

    def __init__(self, detail: str, **extra: Any) -> None:
        super().__init__(detail)
        self.detail = detail
        self.extra = extra


class UnknownCommand(StationError):
    status_code = 404


class CommandBusy(StationError):
    status_code = 409


class LinkIsDown(StationError):
    status_code = 503


class NoReply(StationError):
    status_code = 504


class Rejected(StationError):
    status_code = 502


class NoData(StationError):
    status_code = 404


class Refused(StationError):
    """Not allowed for this client (401 wrong token, 403 watch only, 429 too many wrong tokens)."""

    def __init__(self, detail: str, status_code: int) -> None:
        super().__init__(detail)
        self.status_code = status_code
