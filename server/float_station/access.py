"""Who may command the float: the control-token and same-origin rules for every mutating request.

- Watching (GET, the WebSocket, which carries no commands: it is server to client only) is open to
  every client that can reach the station; the station binds 127.0.0.1 unless told otherwise.
- Commanding (POST/PUT/PATCH/DELETE under /api) is allowed to clients on this computer (loopback) and
  to clients presenting the control token (``Authorization: Bearer <token>`` or ``X-Float-Token``),
  set with ``--token`` or FLOAT_STATION_TOKEN. Served on the LAN without a token, the station is watch
  only for every other client.
- A browser request from another origin (a web page the operator happens to open) is refused even on
  loopback unless that origin was allowed with ``--cors-origin``: no cross-site GO.
- ``GET /api/v1/access`` tells a client which of these applies to it (``control_mode``), so the
  dashboard can show "watch only" and check a token before keeping it.
"""

from __future__ import annotations

import hmac
import ipaddress
from typing import Any, Literal

from .settings import Settings

Control = Literal["local", "token", "watch-only"]

SAFE_METHODS = frozenset({"GET", "HEAD", "OPTIONS"})


def is_loopback(host: str | None) -> bool:
    if not host:
        return False
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.split("%", 1)[0]).is_loopback
    except ValueError:
        return False


def presented_token(headers: dict[str, str]) -> str | None:
    auth = headers.get("authorization", "")
    if auth.lower().startswith("bearer "):
        return auth[7:].strip()
    return headers.get("x-float-token")


def refusal(
    settings: Settings, method: str, path: str, client_host: str | None, headers: dict[str, str]
) -> tuple[int, str] | None:
    """None when the request may go on; else (status, message saying what is needed)."""
    if method.upper() in SAFE_METHODS or not path.startswith("/api/"):
        return None
    origin = headers.get("origin")
    if origin is not None:
        own = {f"http://{headers.get('host', '')}", f"https://{headers.get('host', '')}"}
        if origin not in own and origin not in settings.cors_origins:
            return 403, (
                f"cross-origin command refused: origin {origin} is not this station's; "
                "allow it with --cors-origin if it is yours"
            )
    token = settings.control_token
    given = presented_token(headers)
    if token and given is not None:
        if hmac.compare_digest(given.encode(), token.encode()):
            return None
        return 401, "wrong control token (send Authorization: Bearer <the station's --token>)"
    if is_loopback(client_host):
        return None
    if token:
        return 401, (
            "commands from other computers need the control token: send "
            "Authorization: Bearer <token> (the station's --token / FLOAT_STATION_TOKEN)"
        )
    return 403, (
        "this station serves the network without a control token: clients on other computers can "
        "watch but not command; restart it with --token or FLOAT_STATION_TOKEN to allow them"
    )


def control_mode(settings: Settings, client_host: str | None, headers: dict[str, str]) -> dict[str, Any]:
    """What a command from this client, with these headers, would get; never the token itself.

    Derived from ``refusal`` so the answer cannot drift from what the middleware does. The Origin
    check is left out: it concerns the page a command comes from, not who the client is.
    """
    same_client = {k: v for k, v in headers.items() if k != "origin"}
    why = refusal(settings, "POST", "/api/v1/commands", client_host, same_client)
    offered = presented_token(headers) is not None and bool(settings.control_token)
    control: Control
    if why is None:
        control = "token" if offered else "local"
        detail = (
            "commands allowed: the control token is right"
            if offered
            else "commands allowed: this client is on the station's own computer"
        )
    else:
        control, detail = "watch-only", why[1]
    return {
        "control": control,
        # Whether entering a token could ever help this client: false on a LAN station without one.
        "token_accepted": bool(settings.control_token),
        "token": "right" if control == "token" else "wrong" if offered else "none",
        "detail": detail,
    }
