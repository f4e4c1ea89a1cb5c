"""Who may command the float: the control-token and same-origin rules for every mutating request.

- Watching (GET, the WebSocket, which carries no commands) is open to every client that can reach the
  station; the station binds 127.0.0.1 unless told otherwise.
- Commanding (POST/PUT/PATCH/DELETE under /api) is allowed to clients on this computer (loopback) and
  to clients presenting the control token (``Authorization: Bearer <token>`` or ``X-Float-Token``),
  set with ``--token`` or FLOAT_STATION_TOKEN. Served on the LAN without a token, the station is watch
  only for every other client.
- A browser request from another origin (a web page the operator happens to open) is refused even on
  loopback unless that origin was allowed with ``--cors-origin``: no cross-site GO.
"""

from __future__ import annotations

import hmac
import ipaddress

from .settings import Settings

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
