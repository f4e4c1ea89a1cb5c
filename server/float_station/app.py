"""The FastAPI app: routers under /api/v1, error shapes, the dashboard at /, the API page at /docs."""

from __future__ import annotations

import base64
import hashlib
import mimetypes
import re
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from typing import Any

from fastapi import FastAPI, Request
from fastapi.encoders import jsonable_encoder
from fastapi.exceptions import RequestValidationError
from fastapi.middleware.cors import CORSMiddleware
from fastapi.openapi.docs import get_swagger_ui_html
from fastapi.responses import FileResponse, HTMLResponse, JSONResponse
from fastapi.staticfiles import StaticFiles

from . import access
from .api import commands, journal, missions, replay, sim, status, ws
from .api import fit as fit_api
from .errors import StationError
from .guard import StationGuard
from .hub import Hub
from .protocol import COMMANDS_BY_NAME, ParamError, describe_range
from .settings import Settings
from .station import Station
from .store import Store

API = "/api/v1"
# Every router of the API, mounted under /api/v1; a new resource adds its router here.
ROUTERS = (
    commands.router,
    status.router,
    missions.router,
    journal.router,
    replay.router,
    ws.router,
    fit_api.router,
)
DOCS_ASSETS = "/docs-assets"
MAX_ERRORS_SHOWN = 20  # a body with 700 000 bad keys gets the first few, not a 27 MB answer
ECHO_CHARS = 200  # of any one piece of a bad request echoed back (a key, a value, a sentence)


def create_app(settings: Settings) -> FastAPI:
    problem = access.token_problem(settings.control_token)
    if problem is not None:
        raise ValueError(problem)
    settings.allowed_hosts = tuple(h.strip().lower().rstrip(".") for h in settings.allowed_hosts)
    token_guard = access.TokenGuard()

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        store = Store(settings.db_path)
        station = Station(settings, store, Hub(settings.ws_queue_events))
        app.state.station = station
        try:
            await station.start()
            yield
        finally:
            await station.stop()
            store.close()

    app = FastAPI(
        title="Float Station",
        version="1",
        summary="Control station of the MATE ROV 2026 profiling float: ESPB's serial port as REST + WS",
        lifespan=lifespan,
        docs_url=None,  # served below with local Swagger UI files, not a CDN's
        redoc_url=None,
    )
    app.state.token_guard = token_guard
    for r in ROUTERS:
        app.include_router(r, prefix=API)
    if settings.embedded_sim:  # the Simulator panel's drills and truth: never with a real ESPB
        for r in (sim.router, sim.missions_router):
            app.include_router(r, prefix=API)
    else:
        app.include_router(sim.absent_router, prefix=API)

    @app.middleware("http")
    async def control_access(request: Request, call_next: Any) -> Any:
        why = access.refusal(
            settings,
            request.method,
            request.url.path,
            request.client.host if request.client else None,
            {k.lower(): v for k, v in request.headers.items()},
            token_guard,
            arrived_on=(request.scope.get("server") or (None,))[0],
        )
        if why is not None:
            return _refused(why)
        return await call_next(request)

    if settings.cors_origins:  # closed by default: no CORS headers at all
        app.add_middleware(
            CORSMiddleware,
            allow_origins=list(settings.cors_origins),
            allow_methods=["GET", "POST"],
            allow_headers=["Authorization", "Content-Type", "X-Float-Token"],
        )

    @app.exception_handler(StationError)
    async def station_error(_: Request, exc: StationError) -> JSONResponse:
        return JSONResponse(
            {"detail": exc.detail, **jsonable_encoder(exc.extra)}, status_code=exc.status_code
        )

    @app.exception_handler(ParamError)
    async def param_error(_: Request, exc: ParamError) -> JSONResponse:
        return JSONResponse({"detail": str(exc), "parameter": exc.param}, status_code=422)

    @app.exception_handler(RequestValidationError)
    async def validation_error(request: Request, exc: RequestValidationError) -> JSONResponse:
        all_errors = exc.errors()
        errors = jsonable_encoder(all_errors[:MAX_ERRORS_SHOWN])
        for e in errors:  # echo a bad request back as text: not a megabyte of it, nor a NaN JSON cannot carry
            e["loc"] = [x if isinstance(x, int) else _cut(str(x)) for x in e.get("loc", ())]
            e["msg"] = _cut(str(e.get("msg", "")))
            e.pop("ctx", None)  # repeats the pattern or limit the msg already names
            e.pop("url", None)
        detail = _human(request.url.path, errors)
        for e in errors:
            if "input" in e:
                e["input"] = _short(e["input"], ECHO_CHARS)
        if len(all_errors) > MAX_ERRORS_SHOWN:
            detail += f"; and {len(all_errors) - MAX_ERRORS_SHOWN} more errors not shown"
        return JSONResponse(
            {"detail": detail, "errors": errors, "error_count": len(all_errors)}, status_code=422
        )

    _mount_docs(app)
    _mount_web(app, settings)
    # Outermost, outside even Starlette's ServerErrorMiddleware (so a 500 carries the security headers
    # too): host allow-list, WebSocket origins, watchers' requests in flight, body limit, headers.
    build_stack = app.build_middleware_stack
    app.build_middleware_stack = lambda: StationGuard(build_stack(), settings=settings)  # type: ignore[method-assign]
    return app


def _refused(why: tuple[int, str]) -> JSONResponse:
    status_code, detail = why
    headers = {}
    if status_code == 429 and (m := re.search(r"in ([\d.]+) s", detail)):
        headers["Retry-After"] = str(max(1, round(float(m[1]) + 0.49)))
    return JSONResponse({"detail": detail}, status_code=status_code, headers=headers)


def _mount_docs(app: FastAPI) -> None:
    """/docs with the Swagger UI files from the swagger-ui-bundle package: no CDN, so the API page
    works on an offline pool deck. Its one inline script is allowed by hash, nothing else inline."""
    import swagger_ui_bundle

    app.mount(DOCS_ASSETS, StaticFiles(directory=swagger_ui_bundle.swagger_ui_path), name="docs-assets")
    page = get_swagger_ui_html(
        openapi_url=app.openapi_url or "/openapi.json",
        title=f"{app.title} - API",
        swagger_js_url=f"{DOCS_ASSETS}/swagger-ui-bundle.js",
        swagger_css_url=f"{DOCS_ASSETS}/swagger-ui.css",
        swagger_favicon_url=f"{DOCS_ASSETS}/favicon-32x32.png",
    ).body.decode()
    hashes = " ".join(
        "'sha256-" + base64.b64encode(hashlib.sha256(code.encode()).digest()).decode() + "'"
        for code in re.findall(r"<script>(.*?)</script>", page, flags=re.S)
    )
    csp = (
        f"default-src 'self'; script-src 'self' {hashes}; style-src 'self' 'unsafe-inline'; "
        "img-src 'self' data:; frame-ancestors 'none'"
    )

    @app.get("/docs", include_in_schema=False)
    def docs() -> HTMLResponse:
        return HTMLResponse(page, headers={"Content-Security-Policy": csp})


def _human(path: str, errors: list[dict[str, Any]]) -> str:
    """One readable sentence per error, naming the parameter and, for commands, its valid range."""
    name = path.rstrip("/").rsplit("/", 1)[-1]
    spec = COMMANDS_BY_NAME.get(name) if path.startswith(f"{API}/commands/") else None
    msgs = []
    for e in errors:
        loc = [_cut(str(x), 80) for x in e.get("loc", ()) if x not in ("body", "query", "path")]
        got = f"; got {_short(e['input'])}" if "input" in e and e.get("type") != "missing" else ""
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


def _mount_web(app: FastAPI, settings: Settings) -> None:
    """The dashboard and its vendored Chart.js, served from the repo (the pool deck is offline)."""
    web = settings.web_dir
    mimetypes.add_type("text/javascript", ".js")  # ES modules; some systems map .js elsewhere
    vendor = {
        "/vendor/chart.js": web / "node_modules/chart.js/dist/chart.umd.js",
        "/vendor/chartjs-plugin-annotation.js": web
        / "node_modules/chartjs-plugin-annotation/dist/chartjs-plugin-annotation.min.js",
    }
    for route, path in vendor.items():
        if path.is_file():

            def serve(p: Any = path) -> FileResponse:
                return FileResponse(p, media_type="text/javascript")

            app.add_api_route(route, serve, methods=["GET", "HEAD"], include_in_schema=False)
    if (web / "index.html").is_file():
        app.mount("/", StaticFiles(directory=web, html=True), name="web")
    else:

        @app.get("/", include_in_schema=False)
        def no_dashboard() -> HTMLResponse:
            return HTMLResponse(
                f"<p>Float Station API is running; no dashboard in {web}. See <a href='/docs'>/docs</a>.</p>"
            )
