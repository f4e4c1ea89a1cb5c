"""The station's outer wall, as plain ASGI so it covers every route, the dashboard's files, 404s and the
WebSocket handshake alike:

- a request naming a host that is not this station's (DNS rebinding) is refused before any route runs;
- a WebSocket from a foreign page (its Origin) is refused at the handshake;
- request bodies are limited (a command body is a few hundred bytes);
- another computer without the control token may have only ``requests_per_client`` requests in
  flight at once, and all such watchers together ``watcher_requests_total`` (429 beyond), so a
  watcher's flood, from one computer or many, cannot slow the operator's commands; the station's own
  computer and token holders are never throttled;
- a presented token is checked here once per request or handshake, with the one back-off
  (access.token_verdict), and the result is left in the scope for the routes: no path compares a
  token outside the back-off (the WebSocket caps once did, and told right from wrong at full speed);
- every HTTP response carries the security headers (no framing, no sniffing, no referrer).
"""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Awaitable, Callable, MutableMapping
from typing import Any

from . import access
from .errors import error_body
from .settings import Settings

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]
ASGIApp = Callable[[Scope, Receive, Send], Awaitable[None]]

# data: images only for the dashboard's blank favicon (`<link rel="icon" href="data:,">`): no script.
CSP = "default-src 'self'; img-src 'self' data:; frame-ancestors 'none'"
SECURITY_HEADERS: tuple[tuple[bytes, bytes], ...] = (
    (b"x-frame-options", b"DENY"),
    (b"x-content-type-options", b"nosniff"),
    (b"referrer-policy", b"no-referrer"),
)


class StationGuard:
    def __init__(
        self, app: ASGIApp, settings: Settings, token_guard: access.TokenGuard | None = None
    ) -> None:
        self.app = app
        self.settings = settings
        self.token_guard = token_guard or access.TokenGuard()
        self._in_flight: Counter[str] = Counter()  # requests running per watching client address
        self._watchers_in_flight = 0

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        kind = scope["type"]
        if kind not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        headers = _headers(scope)
        host = headers.get("host")
        arrived_on = (scope.get("server") or (None,))[0]
        if not access.host_allowed(self.settings, host, arrived_on):
            why = (
                f"this station is not {str(host)[:100]!r}: "
                f"use http://127.0.0.1:{self.settings.http_port}/ "
                f"or an allowed name; start the station with --allow-host NAME to add one"
            )
            await (_refuse_ws(send, scope, why) if kind == "websocket" else _answer(send, 403, why))
            return
        client = (scope.get("client") or ("",))[0] or ""
        checked = access.token_verdict(self.settings, client, headers, self.token_guard)
        scope[access.SCOPE_KEY] = checked
        if kind == "websocket":
            origin = headers.get("origin")
            if origin is not None and not access.origin_allowed(self.settings, origin, host, arrived_on):
                # A page on another origin may not watch through the user's browser.
                await _refuse_ws(
                    send, scope, f"WebSocket refused: origin {origin[:100]} is not this station's"
                )
                return
            await self.app(scope, receive, send)
            return
        if access.is_operator(self.settings, client, headers, checked=checked):
            await self._serve(scope, headers, receive, send)
            return
        # The dashboard's own files get more room: a page whose module failed to load is dead, and a
        # browser fetches them 6 at a time; the API, where a request costs the station work, gets less.
        api = scope.get("path", "").startswith("/api/")
        cap = self.settings.requests_per_client * (1 if api else 4)
        if self._in_flight[client] >= cap:
            await _answer(
                send,
                429,
                f"too many requests at once from this computer: at most {cap} in flight; try again shortly",
                [(b"retry-after", b"1")],
            )
            return
        total = self.settings.watcher_requests_total
        if self._watchers_in_flight >= total:
            await _answer(
                send,
                429,
                f"the station is serving {total} watchers' requests at once; try again shortly",
                [(b"retry-after", b"1")],
            )
            return
        self._in_flight[client] += 1
        self._watchers_in_flight += 1
        try:
            await self._serve(scope, headers, receive, send)
        finally:
            self._watchers_in_flight -= 1
            self._in_flight[client] -= 1
            if self._in_flight[client] <= 0:
                del self._in_flight[client]

    async def _serve(self, scope: Scope, headers: dict[str, str], receive: Receive, send: Send) -> None:
        body_receive = await self._limited_body(scope, headers, receive, send)
        if body_receive is None:
            return
        await self.app(scope, body_receive, _with_security_headers(send))

    async def _limited_body(
        self, scope: Scope, headers: dict[str, str], receive: Receive, send: Send
    ) -> Receive | None:
        """The request's receive, or None when the body was too large (413 already sent). A body
        without a length (chunked) is read here first, up to the limit, then handed on."""
        limit = self.settings.max_body_bytes
        too_big = (
            f"request body too large: at most {limit} bytes (a command body is a few hundred); "
            "nothing was done"
        )
        length = headers.get("content-length")
        if length is not None:
            if not length.isdigit():
                await _answer(send, 400, "Content-Length must be a number of bytes")
                return None
            if int(length) > limit:
                await _answer(send, 413, too_big)
                return None
            return receive  # the server never hands on more than Content-Length
        if "transfer-encoding" not in headers:
            return receive
        chunks: list[bytes] = []
        size = 0
        while True:
            message = await receive()
            if message["type"] != "http.request":
                return receive  # disconnected: let the app see it
            size += len(message.get("body", b""))
            if size > limit:
                await _answer(send, 413, too_big)
                return None
            chunks.append(message.get("body", b""))
            if not message.get("more_body", False):
                break
        replay = [{"type": "http.request", "body": b"".join(chunks), "more_body": False}]

        async def replayed() -> Message:
            return replay.pop() if replay else await receive()

        return replayed


def _headers(scope: Scope) -> dict[str, str]:
    return {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope.get("headers", ())}


def _with_security_headers(send: Send) -> Send:
    async def wrapped(message: Message) -> None:
        if message["type"] == "http.response.start":
            present = {k.lower() for k, _ in message.get("headers", ())}
            extra = [(k, v) for k, v in SECURITY_HEADERS if k not in present]
            if b"content-security-policy" not in present:  # /docs sets its own, stricter for scripts
                extra.append((b"content-security-policy", CSP.encode()))
            message["headers"] = [*message.get("headers", ()), *extra]
        await send(message)

    return wrapped


async def _answer(
    send: Send, status: int, detail: str, extra: list[tuple[bytes, bytes]] | None = None
) -> None:
    body = json.dumps(error_body(status, detail)).encode()
    await _with_security_headers(send)(
        {
            "type": "http.response.start",
            "status": status,
            "headers": [
                (b"content-type", b"application/json"),
                (b"content-length", str(len(body)).encode()),
                *(extra or ()),
            ],
        }
    )
    await send({"type": "http.response.body", "body": body})


async def _refuse_ws(send: Send, scope: Scope | None = None, detail: str = "") -> None:
    if scope is not None and "websocket.http.response" in scope.get("extensions", {}):
        # An HTTP 403 the station writes itself, so it carries the security headers and the reason.
        body = json.dumps(error_body(403, detail)).encode()
        headers = [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())]
        headers += [*SECURITY_HEADERS, (b"content-security-policy", CSP.encode())]
        await send({"type": "websocket.http.response.start", "status": 403, "headers": headers})
        await send({"type": "websocket.http.response.body", "body": body})
        return
    # Closing before accepting: the server answers the handshake with HTTP 403.
    await send({"type": "websocket.close", "code": 1008})
