"""Shared by the station's hardening tests (issue 15): the token, this machine's LAN address, raw
requests with a chosen Host header, and a strict JSON reader for WebSocket frames."""

from __future__ import annotations

import json
from typing import Any

import httpx
import pytest

from float_station.testing import lan_address

TOKEN = "hardening-token-1234"
RECORD = (
    '{{"company_number":"EX01","profile_id":1,"time_s":{t},"pressure_kpa":101.30,"depth_m":{d},'
    '"phase":"descent","sensor_depth_m":0.00,"seq":{seq}}}'
)
LAN = lan_address()
needs_lan = pytest.mark.skipif(LAN is None, reason="no non-loopback IPv4 address on this machine")


def strict_json(text: str) -> Any:
    def refuse(name: str) -> None:
        raise AssertionError(f"bare {name} in a WebSocket frame: {text[:200]}")

    return json.loads(text, parse_constant=refuse)


def raw_get(port: int, path: str, host: str, extra: str = "") -> tuple[int, dict[str, str], bytes]:
    """A GET with a chosen Host header (what a page on a rebound name sends)."""
    r = httpx.get(f"http://127.0.0.1:{port}{path}", headers={"Host": host, **header_dict(extra)}, timeout=5)
    return r.status_code, dict(r.headers), r.content


def header_dict(extra: str) -> dict[str, str]:
    return dict(h.split(": ", 1) for h in extra.split("\n") if h)
