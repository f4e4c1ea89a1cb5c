"""Who may reach the station and who may command the float.

- Every request and the WebSocket handshake must name the station by an allowed host (``Host``):
  the loopback names, the ``--host`` address (when serving 0.0.0.0: the address the request reached,
  never another IP literal) and names given with ``--allow-host``. A hostile page whose own DNS name
  was re-pointed at this computer (DNS rebinding) sends its own name, so it is refused before any
  route runs.
- Watching (GET, the WebSocket, which carries no commands: it is server to client only) is open to
  every client that can reach the station; the station binds 127.0.0.1 unless told otherwise.
- Commanding (POST/PUT/PATCH/DELETE under /api, ``POST /status/refresh`` included: it writes to
  ESPB) is allowed to clients on this computer (loopback) and to clients presenting the control token
  (``Authorization: Bearer <token>`` or ``X-Float-Token``), set with FLOAT_STATION_TOKEN or
  ``--token``. Served on the LAN without a token, the station is watch only for every other client.
- A browser request from a page that is not the station's own (its Origin is not the host and port
  the request names) is refused, even on loopback, unless that origin was allowed with
  ``--cors-origin``: no cross-site GO. The WebSocket refuses such pages too.
- Wrong tokens are slowed down per client: after a few, that client must wait (429, Retry-After)
  before any token of its is checked again, so the token cannot be guessed at network speed.
- ``GET /api/v1/access`` tells a client which of these applies to it (``control_mode``), so the
  dashboard can show "watch only" and check a token before keeping it.
"""

from __future__ import annotations

import hmac
import ipaddress
import time
from dataclasses import dataclass, field
from typing import Any, Literal
from urllib.parse import urlsplit

from .settings import Settings

Control = Literal["local", "token", "watch-only"]

SAFE_METHODS = frozenset({"GET", "HEAD", "OPTIONS"})
LOOPBACK_NAMES = frozenset({"localhost", "127.0.0.1", "::1"})
WILDCARD_HOSTS = frozenset({"0.0.0.0", "::", ""})
MIN_TOKEN_LENGTH = 12  # characters; with the back-off below, far beyond guessing on a pool deck
FREE_WRONG_TOKENS = 5  # typos allowed before a client has to wait
MAX_LOCKOUT_S = 60.0
MAX_TRACKED = 10_000  # client addresses whose wrong tokens are remembered


def ip_of(name: str | None) -> ipaddress.IPv4Address | ipaddress.IPv6Address | None:
    """An IP literal as an address (an IPv4-mapped IPv6 one as the IPv4 it carries), else None."""
    if not name:
        return None
    try:
        addr = ipaddress.ip_address(name.split("%", 1)[0])
    except ValueError:
        return None
    if isinstance(addr, ipaddress.IPv6Address) and addr.ipv4_mapped is not None:
        return addr.ipv4_mapped
    return addr


def is_loopback(host: str | None) -> bool:
    if host == "localhost":
        return True
    addr = ip_of(host)
    return addr is not None and addr.is_loopback


def token_problem(token: str | None) -> str | None:
    """Why a control token cannot be used (None when it can, or when there is none)."""
    if token is None:
        return None
    if len(token) < MIN_TOKEN_LENGTH:
        return (
            f"the control token must be at least {MIN_TOKEN_LENGTH} characters (got {len(token)}); "
            "pick a long random one, e.g. `python3 -c 'import secrets; print(secrets.token_urlsafe(18))'`"
        )
    if not token.isprintable() or token != token.strip():
        return "the control token must be printable characters without leading or trailing spaces"
    return None


# ---- hosts and origins --------------------------------------------------------------------------------


def split_host(host: str) -> tuple[str, int | None]:
    """``Host`` header (or an origin's netloc) -> (lower-case name without brackets, port or None)."""
    host = host.strip().lower()
    port: int | None = None
    if host.startswith("["):
        name, _, rest = host[1:].partition("]")
        if rest.startswith(":") and rest[1:].isdigit():
            port = int(rest[1:])
    else:
        name, sep, tail = host.rpartition(":")
        if sep and tail.isdigit() and ":" not in name:
            port = int(tail)
        else:
            name = host
    return name.rstrip("."), port


def host_allowed(settings: Settings, host: str | None, arrived_on: str | None = None) -> bool:
    """Whether a request naming the station ``host`` (its Host header) is for this station.
    ``arrived_on``: the local address the connection came in on (ASGI ``scope["server"][0]``)."""
    if host is None:
        return True  # HTTP/1.0 without Host: no browser sends that, and it names no foreign site
    name, _ = split_host(host)
    if name in LOOPBACK_NAMES or name in settings.allowed_hosts or name == settings.host.lower():
        return True
    addr = ip_of(name)
    if addr is None:
        return False  # a DNS name nobody allowed: what a rebinding page sends
    if addr.is_loopback:
        return True
    # Serving every address: only the one this request reached is this computer's. Any other IP
    # literal is some other machine's, e.g. the page of a hostile server the browser is on.
    return settings.host in WILDCARD_HOSTS and addr == ip_of(arrived_on)


def origin_allowed(settings: Settings, origin: str, host: str | None, arrived_on: str | None = None) -> bool:
    """Whether a page at ``origin`` is the station's own: the very host and port the request names
    (a page on another local port, on a rebound name or on another machine's address is not), or a
    --cors-origin."""
    if origin in settings.cors_origins:
        return True
    try:
        parts = urlsplit(origin)
        port = parts.port
    except ValueError:
        return False
    if parts.scheme not in ("http", "https") or not parts.hostname or parts.path not in ("", "/"):
        return False
    if not host_allowed(settings, parts.netloc, arrived_on):
        return False
    default = 443 if parts.scheme == "https" else 80
    name, _ = split_host(parts.netloc)
    req_port: int | None
    if host is None:
        req_name, req_port = name, settings.http_port
    else:
        req_name, req_port = split_host(host)
    same_name = name == req_name or (is_loopback(name) and is_loopback(req_name))
    return same_name and (port or default) == (req_port or default)


# ---- wrong tokens -------------------------------------------------------------------------------------


@dataclass
class TokenGuard:
    """Wrong control tokens per client address: after FREE_WRONG_TOKENS, each further one doubles the
    wait (1 s, 2 s, ... up to MAX_LOCKOUT_S) before that client's tokens are checked again. At most
    MAX_TRACKED addresses are remembered: beyond that the one whose last wrong token is oldest is
    forgotten, preferring one whose wait is over, so a spray of addresses never resets everyone."""

    clock: Any = time.monotonic
    _wrong: dict[str, int] = field(default_factory=dict)  # in order of the last wrong token (LRU)
    _until: dict[str, float] = field(default_factory=dict)

    def wait_s(self, client: str | None) -> float:
        return max(0.0, self._until.get(client or "", 0.0) - self.clock())

    def wrong(self, client: str | None) -> None:
        key = client or ""
        n = self._wrong[key] = self._wrong.pop(key, 0) + 1  # re-inserted: now the most recent
        if n > FREE_WRONG_TOKENS:
            self._until[key] = self.clock() + min(MAX_LOCKOUT_S, 2.0 ** (n - FREE_WRONG_TOKENS - 1))
        while len(self._wrong) > MAX_TRACKED:  # bounded memory under a spray of source addresses
            self._forget(self._least_recent())

    def right(self, client: str | None) -> None:
        self._forget(client or "")

    def _least_recent(self) -> str:
        now = self.clock()
        for i, key in enumerate(self._wrong):
            if self._until.get(key, 0.0) <= now:
                return key
            if i >= 100:  # a bounded look: past that, the oldest goes even if still waiting
                break
        return next(iter(self._wrong))

    def _forget(self, key: str) -> None:
        self._wrong.pop(key, None)
        self._until.pop(key, None)


TokenVerdict = Literal["none", "right", "wrong", "wait"]
SCOPE_KEY = "float_station.token"  # the request's one token check (guard.py), read by the routes


def token_verdict(
    settings: Settings, client_host: str | None, headers: dict[str, str], guard: TokenGuard | None
) -> TokenVerdict:
    """The one token check, with the one back-off, for every path that looks at a token (commands,
    /access, the WebSocket handshake and its caps, the watchers' request caps): "wait" while the back-off
    runs, and then the token is not even compared, so no answer can tell a right one from a wrong one."""
    token, given = settings.control_token, presented_token(headers)
    if not token or given is None:
        return "none"
    right = hmac.compare_digest(given.encode(), token.encode())
    if is_loopback(client_host):
        return "right" if right else "wrong"  # this computer needs no token: never slowed down
    guard = guard or TokenGuard()
    if guard.wait_s(client_host) > 0:
        return "wait"
    if right:
        guard.right(client_host)
        return "right"
    guard.wrong(client_host)
    return "wrong"


def is_operator(
    settings: Settings,
    client_host: str | None,
    headers: dict[str, str],
    guard: TokenGuard | None = None,
    checked: TokenVerdict | None = None,
) -> bool:
    """The station's own computer, or a client presenting the right control token: never throttled
    (a watcher's flood must not slow the operator's commands). ``checked``: this request's token check
    already made (guard.py), so one request counts as one try."""
    if is_loopback(client_host):
        return True
    return (checked or token_verdict(settings, client_host, headers, guard)) == "right"


def presented_token(headers: dict[str, str]) -> str | None:
    auth = headers.get("authorization", "")
    if auth.lower().startswith("bearer "):
        return auth[7:].strip()
    return headers.get("x-float-token")


def refusal(
    settings: Settings,
    method: str,
    path: str,
    client_host: str | None,
    headers: dict[str, str],
    guard: TokenGuard | None = None,
    *,
    commands: bool = False,
    arrived_on: str | None = None,
    checked: TokenVerdict | None = None,
) -> tuple[int, str] | None:
    """None when the request may go on; else (status, message saying what is needed). ``commands``:
    the request needs command rights although it is a GET (it writes to ESPB)."""
    if not commands and (method.upper() in SAFE_METHODS or not path.startswith("/api/")):
        return None
    origin = headers.get("origin")
    if origin is not None and not origin_allowed(settings, origin, headers.get("host"), arrived_on):
        return 403, (
            f"cross-origin command refused: origin {origin[:100]} is not this station's; "
            "allow it with --cors-origin if it is yours"
        )
    token = settings.control_token
    given = presented_token(headers)
    if token and given is not None and is_loopback(client_host):
        # This computer needs no token, so it is never slowed down; a wrong one is still named wrong.
        if hmac.compare_digest(given.encode(), token.encode()):
            return None
        return 401, "wrong control token (send Authorization: Bearer <the station's --token>)"
    if token and given is not None:
        guard = guard or TokenGuard()
        verdict = checked or token_verdict(settings, client_host, headers, guard)
        if verdict == "wait":
            wait = max(guard.wait_s(client_host), 0.1)
            return 429, (
                f"too many wrong control tokens from this client: try again in {wait:.0f} s"
                if wait >= 1
                else f"too many wrong control tokens from this client: try again in {wait:.1f} s"
            )
        if verdict == "right":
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


def control_mode(
    settings: Settings,
    client_host: str | None,
    headers: dict[str, str],
    guard: TokenGuard | None = None,
    checked: TokenVerdict | None = None,
) -> dict[str, Any]:
    """What a command from this client, with these headers, would get; never the token itself.

    Derived from ``refusal`` so the answer cannot drift from what the middleware does. The Origin
    check is left out: it concerns the page a command comes from, not who the client is.
    """
    same_client = {k: v for k, v in headers.items() if k != "origin"}
    why = refusal(settings, "POST", "/api/v1/commands", client_host, same_client, guard, checked=checked)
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
