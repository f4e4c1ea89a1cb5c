"""The FastAPI app: routers under /api/v1, error shapes, the dashboard at /, the API page at /docs."""

from __future__ import annotations

import base64
import hashlib
import mimetypes
import re
import time
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from typing import Any

from fastapi import FastAPI, Request
from fastapi.middleware.cors import CORSMiddleware
from fastapi.openapi.docs import get_swagger_ui_html
from fastapi.responses import FileResponse, HTMLResponse, JSONResponse
from fastapi.staticfiles import StaticFiles

from . import access, error_answers
from .api import (
    auto_download,
    commands,
    flash_log,
    float_profile,
    history,
    journal,
    missions,
    power,
    replay,
    sim,
    status,
    ws,
)
from .api import fit as fit_api
from .error_answers import PagesMount, publish_errors
from .errors import error_body
from .guard import StationGuard
from .hub import Hub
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
    history.router,
    auto_download.router,
    replay.router,
    ws.router,
    fit_api.router,
    float_profile.router,
    power.router,
    flash_log.router,
)
DOCS_ASSETS = "/docs-assets"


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
            fits = getattr(app.state, "fit_jobs", None)
            if fits is not None:
                fits.close()  # their worker processes end now, not when they are done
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
            checked=request.scope.get(access.SCOPE_KEY),  # the one token check (guard.py)
        )
        if why is not None:
            if request.url.path.startswith(f"{API}/sim/"):
                _journal_refused_drill(app, request, why)
            return _refused(why)
        return await call_next(request)

    if settings.cors_origins:  # closed by default: no CORS headers at all
        app.add_middleware(
            CORSMiddleware,
            allow_origins=list(settings.cors_origins),
            allow_methods=["GET", "POST"],
            allow_headers=["Authorization", "Content-Type", "X-Float-Token"],
        )

    error_answers.install(app)
    _publish_document(app)
    _mount_docs(app)
    _mount_web(app, settings)
    # Outermost, outside even Starlette's ServerErrorMiddleware (so a 500 carries the security headers
    # too): host allow-list, WebSocket origins, watchers' requests in flight, body limit, headers.
    build_stack = app.build_middleware_stack
    app.build_middleware_stack = lambda: StationGuard(  # type: ignore[method-assign]
        build_stack(), settings=settings, token_guard=token_guard
    )
    return app


REFUSED_DRILLS_BURST = (30, 10.0)  # refused drills journaled: at most 30 per 10 s (a flood fills no disk)


def _journal_refused_drill(app: FastAPI, request: Request, why: tuple[int, str]) -> None:
    """A drill the access layer refused is journaled like one float-sim refused (the drill journal
    says who tried what), at most REFUSED_DRILLS_BURST of them in a window."""
    sim_store = getattr(getattr(app.state, "station", None), "sim_store", None)
    if sim_store is None:
        return
    now = time.monotonic()
    count, window_s = REFUSED_DRILLS_BURST
    recent = [t for t in getattr(app.state, "refused_drills_at", []) if now - t < window_s]
    if len(recent) >= count:
        return
    app.state.refused_drills_at = [*recent, now]
    client = request.client.host if request.client else None
    line = f"{request.method} {request.url.path[:120]}"
    sim_store.add_drill(
        time.time(), client, line, False, {"event": "refused", "status": why[0], "error": why[1]}
    )


def _refused(why: tuple[int, str]) -> JSONResponse:
    status_code, detail = why
    headers = {}
    if status_code == 429 and (m := re.search(r"in ([\d.]+) s", detail)):
        headers["Retry-After"] = str(max(1, round(float(m[1]) + 0.49)))
    return JSONResponse(error_body(status_code, detail), status_code=status_code, headers=headers)


def _publish_document(app: FastAPI) -> None:
    """/openapi.json: FastAPI's document, with every error status of every operation (error_answers)
    and the drills of the float-sim this station runs (api/sim.py), built once when first asked."""
    build = app.openapi

    def document() -> dict[str, Any]:
        if app.openapi_schema is None:
            doc = publish_errors(build())
            station = getattr(app.state, "station", None)
            sim.publish_drills(doc, getattr(station, "sim_control", None))
            app.openapi_schema = doc
        return app.openapi_schema

    app.openapi = document  # type: ignore[method-assign]


def _mount_docs(app: FastAPI) -> None:
    """/docs with the Swagger UI files from the swagger-ui-bundle package: no CDN, so the API page
    works on an offline pool deck. Its one inline script is allowed by hash, nothing else inline."""
    import swagger_ui_bundle

    app.mount(DOCS_ASSETS, StaticFiles(directory=swagger_ui_bundle.swagger_ui_path), name="docs-assets")
    body = get_swagger_ui_html(
        openapi_url=app.openapi_url or "/openapi.json",
        title=f"{app.title} - API",
        swagger_js_url=f"{DOCS_ASSETS}/swagger-ui-bundle.js",
        swagger_css_url=f"{DOCS_ASSETS}/swagger-ui.css",
        swagger_favicon_url=f"{DOCS_ASSETS}/favicon-32x32.png",
    ).body
    page = bytes(body).decode()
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
        # Never over the API's paths: there a wrong method is the API's 405, an unknown path its 404.
        app.router.routes.append(PagesMount("/", StaticFiles(directory=web, html=True), name="web"))
    else:

        @app.get("/", include_in_schema=False)
        def no_dashboard() -> HTMLResponse:
            return HTMLResponse(
                f"<p>Float Station API is running; no dashboard in {web}. See <a href='/docs'>/docs</a>.</p>"
            )
