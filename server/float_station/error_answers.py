"""Every error answer as an ``ErrorBody`` (errors.py), and the OpenAPI document saying so.

- ``install(app)``: the exception handlers: the station's own errors, command parameter errors,
  FastAPI's request validation (422, naming the field and its valid range) and unreadable bodies
  (400), Starlette's 404 / 405 (with an ``Allow`` listing every method the path has);
- ``publish_errors(doc)``: adds to each operation of the document the error statuses every route
  shares (who may command, the body limit, the watchers' cap, validation), each with ErrorBody's
  schema, so a new route only declares its own with ``errors.answers(...)``;
- ``PagesMount``: the dashboard's files at ``/``, never shadowing the API's paths (an unknown
  ``/api/...`` path is a JSON 404, a known one with the wrong method a 405 with its own methods).
"""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI, Request
from fastapi.encoders import jsonable_encoder
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException
from starlette.routing import Match, Mount
from starlette.types import Scope

from .errors import MEANINGS, ErrorBody, StationError, error_body
from .protocol import COMMANDS_BY_NAME, ParamError, ParamSpec, describe_range

API = "/api/v1"
MAX_ERRORS_SHOWN = 20  # a body with 700 000 bad keys gets the first few, not a 27 MB answer
ECHO_CHARS = 200  # of any one piece of a bad request echoed back (a key, a value, a sentence)
NOT_THE_PAGES = ("/api/", "/openapi.json", "/docs")  # paths the dashboard's files never answer


def install(app: FastAPI) -> None:
    @app.exception_handler(StationError)
    async def station_error(_: Request, exc: StationError) -> JSONResponse:
        extra = jsonable_encoder(exc.extra)
        body = error_body(exc.status_code, exc.detail, exc.reason, **extra)
        # Retry-After of a 429 (heavy.Overloaded), Allow of a 405
        return JSONResponse(body, status_code=exc.status_code, headers=getattr(exc, "headers", None))

    @app.exception_handler(ParamError)
    async def param_error(_: Request, exc: ParamError) -> JSONResponse:
        spec = COMMANDS_BY_NAME.get(exc.command)
        p = next((q for q in spec.params if q.name == exc.param), None) if spec else None
        body = error_body(422, str(exc), "out_of_range", field=exc.param, parameter=exc.param)
        if p is not None:
            body["valid"] = valid_of(p)
        return JSONResponse(body, status_code=422)

    @app.exception_handler(RequestValidationError)
    async def validation_error(request: Request, exc: RequestValidationError) -> JSONResponse:
        return JSONResponse(validation_body(request.url.path, exc.errors()), status_code=422)

    @app.exception_handler(HTTPException)
    async def http_error(request: Request, exc: HTTPException) -> JSONResponse:
        status = exc.status_code
        headers = dict(exc.headers or {})
        if status == 405:
            allowed = allowed_methods(app, request.scope)
            headers["Allow"] = ", ".join(allowed)
            detail = f"{request.method} is not a method of {request.url.path}: use {' or '.join(allowed)}"
        elif status == 404:
            detail = f"no such path: {request.url.path[:ECHO_CHARS]} (the API is listed at /docs)"
        elif status == 400 and exc.detail == "There was an error parsing the body":
            detail = (
                "the request body could not be read: send UTF-8 JSON (at most a few levels deep) "
                'such as {"params": {...}}'
            )
        else:
            detail = str(exc.detail)
        return JSONResponse(error_body(status, detail), status_code=status, headers=headers)


METHODS = ("GET", "HEAD", "POST", "PUT", "PATCH", "DELETE", "OPTIONS")


def allowed_methods(app: FastAPI, scope: Scope) -> list[str]:
    """Every method some route of the app serves at this path, asked of the routes themselves (a
    path with a GET route and a POST route lists both); the static files' mounts answer GET, HEAD."""
    routes = [r for r in app.router.routes if not isinstance(r, Mount)]
    allowed = [m for m in METHODS if any(r.matches({**scope, "method": m})[0] is Match.FULL for r in routes)]
    return allowed or ["GET", "HEAD"]


class PagesMount(Mount):
    """The dashboard's static files at ``/``, for every path that is not the API's or the docs'."""

    def matches(self, scope: Scope) -> tuple[Match, Scope]:
        path = scope.get("path", "")
        if path == "/api" or any(path == p.rstrip("/") or path.startswith(p) for p in NOT_THE_PAGES):
            return Match.NONE, {}
        return super().matches(scope)


# ---- request validation -------------------------------------------------------------------------------


def validation_body(path: str, all_errors: Any) -> dict[str, Any]:
    """A 422 ErrorBody for FastAPI's validation errors: the first error's field, reason and valid
    range; one sentence per error in ``detail``; the errors themselves, each cut to size."""
    all_errors = list(all_errors)
    first = all_errors[0] if all_errors else {}
    valid = _valid_from(path, first)
    errors = jsonable_encoder(all_errors[:MAX_ERRORS_SHOWN])
    for e in errors:  # echo a bad request back as text: not a megabyte of it, nor a NaN JSON cannot carry
        e["loc"] = [x if isinstance(x, int) else _cut(str(x)) for x in e.get("loc", ())]
        e["msg"] = _cut(str(e.get("msg", "")))
        if e.get("type") == "json_invalid" and (e.get("ctx") or {}).get("error"):
            e["msg"] = _cut(f"{e['msg']}: {e['ctx']['error']}")
        e.pop("ctx", None)  # repeats the pattern or limit the msg already names
        e.pop("url", None)
    detail = _human(path, errors)
    for e in errors:
        if "input" in e:
            e["input"] = _short(e["input"], ECHO_CHARS)
    if len(all_errors) > MAX_ERRORS_SHOWN:
        detail += f"; and {len(all_errors) - MAX_ERRORS_SHOWN} more errors not shown"
    field = _field_of(first)
    return error_body(
        422,
        detail,
        str(first.get("type") or "invalid"),
        field=field,
        valid=valid,
        errors=errors,
        error_count=len(all_errors),
    )


def valid_of(p: ParamSpec) -> dict[str, Any]:
    """A command parameter's valid input (the contract's range or choices)."""
    if p.kind == "text" and p.choices:
        return {"choices": list(p.choices), "text": describe_range(p)}
    out: dict[str, Any] = {"min": p.min, "max": p.max, "text": describe_range(p)}
    if p.kind == "text":
        out["pattern"] = "^[A-Za-z0-9_-]+$"
    elif p.unit:
        out["unit"] = p.unit
    return out


def _field_of(error: dict[str, Any]) -> str | None:
    loc = [str(x) for x in error.get("loc", ()) if not isinstance(x, int)]
    loc = [x for x in loc if x not in ("body", "query", "path", "header", "params")]
    return _cut(loc[-1], 80) if loc else None


def _valid_from(path: str, error: dict[str, Any]) -> dict[str, Any] | None:
    field = _field_of(error)
    name = path.rstrip("/").rsplit("/", 1)[-1]
    spec = COMMANDS_BY_NAME.get(name) if path.startswith(f"{API}/commands/") else None
    if spec is not None and field is not None:
        p = next((q for q in spec.params if q.name == field), None)
        if p is not None:
            return valid_of(p)
    ctx = error.get("ctx") or {}
    out: dict[str, Any] = {}
    for key, to in (("ge", "min"), ("gt", "min"), ("le", "max"), ("lt", "max")):
        if isinstance(ctx.get(key), int | float):
            out[to] = ctx[key]
    if isinstance(ctx.get("pattern"), str):
        out["pattern"] = ctx["pattern"]
    if isinstance(ctx.get("expected"), str):
        out["text"] = f"one of {ctx['expected']}"
    return out or None


def _human(path: str, errors: list[dict[str, Any]]) -> str:
    """One readable sentence per error, naming the parameter and, for commands, its valid range."""
    name = path.rstrip("/").rsplit("/", 1)[-1]
    spec = COMMANDS_BY_NAME.get(name) if path.startswith(f"{API}/commands/") else None
    msgs = []
    for e in errors:
        loc = [_cut(str(x), 80) for x in e.get("loc", ()) if x not in ("body", "query", "path")]
        got = f"; got {_short(e['input'])}" if "input" in e and e.get("type") != "missing" else ""
        if e.get("type") == "json_invalid":
            at = e.get("loc", [None, None])[-1]
            msgs.append(f"the body is not valid JSON ({e.get('msg')} at character {at})")
            continue
        if spec is not None:
            params = {p.name: p for p in spec.params}
            pname = loc[-1] if loc else ""
            if pname in params:
                what = "is missing" if e.get("type") == "missing" else "must be"
                rng = describe_range(params[pname])
                msgs.append(
                    f"{spec.name}: parameter {pname} {what}"
                    + (f"; it must be {rng}" if what == "is missing" else f" {rng}{got}")
                )
                continue
            if e.get("type") == "extra_forbidden":
                valid = ", ".join(params) or "none"
                msgs.append(f"{spec.name}: unknown parameter {pname} (valid parameters: {valid})")
                continue
            if loc == ["params"] and e.get("type") == "missing":
                need = ", ".join(f"{p.name} ({describe_range(p)})" for p in spec.params)
                msgs.append(f'{spec.name}: body {{"params": {{...}}}} is required with {need}')
                continue
        msgs.append(f"{'.'.join(loc) or 'request'}: {e.get('msg', 'invalid')}{got}")
    return "; ".join(_cut(m, 2 * ECHO_CHARS) for m in msgs)


def _cut(text: str, limit: int = ECHO_CHARS) -> str:
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _short(value: Any, limit: int = 80) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


# ---- the document -------------------------------------------------------------------------------------

REF = "#/components/schemas/ErrorBody"
COMMAND_METHODS = frozenset({"post", "put", "patch", "delete"})


def shared_statuses(path: str, method: str, op: dict[str, Any]) -> dict[int, str]:
    """The error statuses any route can answer whatever its body does, with why (access.py, guard.py,
    FastAPI's validation): a route need not declare them."""
    unreadable = "; or a body that cannot be read (not UTF-8, JSON nested too deep)"
    out = {
        400: "a Content-Length that is not a number" + (unreadable if "requestBody" in op else ""),
        403: "the Host names another station (DNS rebinding)",
        413: MEANINGS[413],
        429: "another computer without the control token has too many requests in flight (Retry-After: 1)",
    }
    if method in COMMAND_METHODS and path.startswith("/api/"):
        out[401] = MEANINGS[401]
        out[403] = MEANINGS[403]
        out[429] += ", or this client sent too many wrong tokens (Retry-After: seconds to wait)"
    if op.get("parameters") or "requestBody" in op:
        out[422] = MEANINGS[422]
    return out


def publish_errors(doc: dict[str, Any]) -> dict[str, Any]:
    """Every error status of every operation with ErrorBody's schema (in place; returns ``doc``)."""
    schemas = doc.setdefault("components", {}).setdefault("schemas", {})
    body = ErrorBody.model_json_schema(ref_template="#/components/schemas/{model}")
    for name, sub in body.pop("$defs", {}).items():
        schemas.setdefault(name, sub)
    schemas["ErrorBody"] = body
    for path, item in doc.get("paths", {}).items():
        for method, op in item.items():
            if not isinstance(op, dict) or "responses" not in op:
                continue
            _confirm_flags_required(op)
            responses = op["responses"]
            for status, why in shared_statuses(path, method, op).items():
                key = str(status)
                if key in responses:
                    responses[key]["description"] = _joined(responses[key].get("description"), why)
                else:
                    responses[key] = {"description": why}
            for key, answer in responses.items():
                if key.isdigit() and int(key) >= 400:  # every error: ErrorBody, whatever FastAPI put there
                    answer["content"] = {"application/json": {"schema": {"$ref": REF}}}
    for unused in ("HTTPValidationError", "ValidationError"):
        schemas.pop(unused, None)
    return doc


CONFIRM_FLAG = {"enum": [True], "x-confirm": True}


def _confirm_flags_required(op: dict[str, Any]) -> None:
    """A destructive action's ``confirm=true`` (json_schema_extra=CONFIRM_FLAG) is documented as what it
    is, required and true; the route itself answers its absence with 400 saying what it would do."""
    for param in op.get("parameters", []):
        schema = param.get("schema", {})
        if schema.pop("x-confirm", False):
            param["required"] = True
            schema.pop("default", None)


def _joined(first: str | None, more: str) -> str:
    if not first or first == "Validation Error":
        return more
    return first if more in first else f"{first}; or {more}"
