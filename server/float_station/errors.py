"""Errors the routes turn into HTTP statuses, and the one body every error answer has (``ErrorBody``).

Every error the station sends, from a route, FastAPI's request validation, the access checks or the
outer wall (guard.py), is an ``ErrorBody``: ``detail`` (the sentence for a person), ``reason`` (a
short code for a script), and where it is about one input its ``field`` and what is ``valid`` there.
The OpenAPI document declares it for each status a route can answer: ``answers(404, 409)`` on the
route for its own statuses, and app.py's ``publish_errors`` adds those every route shares (access,
body limit, request validation), so a new route declares only what its own body raises.
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field

# The reason of an answer with no more particular one, by status.
REASONS: dict[int, str] = {
    400: "bad_request",
    401: "unauthorized",
    403: "forbidden",
    404: "not_found",
    405: "method_not_allowed",
    409: "conflict",
    413: "too_large",
    422: "invalid",
    429: "too_many_requests",
    500: "internal_error",
    502: "rejected",
    503: "unavailable",
    504: "no_reply",
}

# What each status means wherever it occurs (a route adds its own words with answers(..., why=)).
MEANINGS: dict[int, str] = {
    400: "the request could not be read: a body that is not text JSON can carry (not UTF-8, nested too "
    "deep) or a Content-Length that is not a number",
    401: "commands from another computer need the control token, or the token sent is wrong",
    403: "refused: a Host that is not this station's (DNS rebinding), a command from another origin, or "
    "a watch-only station (served on the network without a control token)",
    404: "no such resource (the message lists what exists)",
    405: "this method is not one of the path's; the Allow header lists those that are",
    409: "the station is busy with something that must finish first (the message says what)",
    413: "the request body is larger than the station accepts (64 KiB); nothing was done",
    422: "a parameter or the body is missing, malformed or out of range: `field` names it and `valid` "
    "says what is accepted",
    429: "too many requests: another computer without the token has too many in flight, or sent too "
    "many wrong tokens (Retry-After says when to try again)",
    502: "ESPB or the float answered, but not with this command's acceptance: not committed",
    503: "ESPB's serial link is down (unplugged by a drill, a cable, a restart) or its queue is full",
    504: "no answer in time",
}


class Valid(BaseModel):
    """What the input would have been accepted as."""

    model_config = ConfigDict(extra="allow")
    min: float | None = Field(None, description="lowest value accepted (text: shortest length)")
    max: float | None = Field(None, description="highest value accepted (text: longest length)")
    choices: list[str] | None = Field(None, description="the only values accepted")
    pattern: str | None = Field(None, description="a regular expression the text must match")
    unit: str | None = None
    text: str | None = Field(None, description="the same in words, e.g. 'a number in [0, 1]'")


class FieldError(BaseModel):
    """One of the problems found in a request (``errors`` of a 422)."""

    model_config = ConfigDict(extra="allow")
    loc: list[str | int] = Field(description="where: body/query/path, then the field's name")
    msg: str
    type: str = Field(description="pydantic's error type, e.g. missing, greater_than_equal")
    input: str | None = Field(None, description="what was sent, as text, cut to 200 characters")


class ErrorBody(BaseModel):
    """The body of every error answer (4xx and 5xx) the station sends."""

    model_config = ConfigDict(extra="allow")
    detail: str = Field(description="what was wrong and what would be valid, for a person")
    reason: str = Field(
        description="a short code: bad_request, unauthorized, forbidden, not_found, method_not_allowed, "
        "conflict, too_large, invalid (or the validation error's type, e.g. missing, "
        "greater_than_equal, literal_error, json_invalid), too_many_requests, rejected, unavailable, "
        "no_reply, ..."
    )
    field: str | None = Field(None, description="the parameter or field it is about, if one")
    valid: Valid | None = Field(None, description="what that field accepts, when known")
    errors: list[FieldError] | None = Field(None, description="each problem (422), at most 20")
    error_count: int | None = Field(None, description="how many problems there were (422)")
    command: dict[str, Any] | None = Field(
        None, description="a command that failed: its result (as the 200 answer, phase 'failed')"
    )


def error_body(status: int, detail: str, reason: str | None = None, **extra: Any) -> dict[str, Any]:
    """An ErrorBody as JSON data (keys that are None left out)."""
    body = {"detail": detail, "reason": reason or REASONS.get(status, "error")}
    body.update({k: v for k, v in extra.items() if v is not None})
    return body


def answers(*codes: int, why: dict[int, str] | None = None) -> dict[int | str, dict[str, Any]]:
    """``responses=`` for a route: each status with the ErrorBody schema and what it means there."""
    why = why or {}
    return {c: {"model": ErrorBody, "description": why.get(c, MEANINGS.get(c, "error"))} for c in codes}


class StationError(Exception):
    """An error a route turns into an HTTP status with ``detail``."""

    status_code = 500
    reason: str | None = None  # None: the status's (REASONS)

    def __init__(self, detail: str, **extra: Any) -> None:
        super().__init__(detail)
        self.detail = detail
        self.extra = extra


class UnknownCommand(StationError):
    status_code = 404
    reason = "unknown_command"


class CommandBusy(StationError):
    status_code = 409
    reason = "busy"


class LinkIsDown(StationError):
    status_code = 503
    reason = "link_down"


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
