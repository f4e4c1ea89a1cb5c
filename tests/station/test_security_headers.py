"""Security headers on every answer (issue 15): pages, API, errors, a 500 and a refused WebSocket
handshake; /docs served from the station's own Swagger UI files."""

from __future__ import annotations

import re

import httpx
import pytest
from harness import RunningStation
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect


@pytest.mark.parametrize(
    "path", ["/", "/app.js", "/api/v1/status", "/api/v1/missions/999", "/api/v1/journal?limit=0", "/nope"]
)
def test_every_response_carries_the_security_headers(station: RunningStation, path: str) -> None:
    r = httpx.get(station.base + path, timeout=5)
    assert (
        r.headers["content-security-policy"]
        == "default-src 'self'; img-src 'self' data:; frame-ancestors 'none'"
    )
    assert r.headers["x-frame-options"] == "DENY"
    assert r.headers["x-content-type-options"] == "nosniff"
    assert r.headers["referrer-policy"] == "no-referrer"


def test_docs_use_only_the_stations_own_swagger_ui_files(station: RunningStation) -> None:
    r = httpx.get(station.base + "/docs", timeout=5)
    assert r.status_code == 200
    html = r.text
    assert "cdn" not in html.lower() and "https://" not in html and "http://" not in html
    assets = re.findall(r"""(?:src|href)=['"]([^'"]+)['"]""", html)
    assert any(a.endswith("swagger-ui-bundle.js") for a in assets)
    assert any(a.endswith("swagger-ui.css") for a in assets)
    for a in assets:
        assert a.startswith("/"), a
        assert httpx.get(station.base + a, timeout=5).status_code == 200, a
    assert "script-src 'self' 'sha256-" in r.headers["content-security-policy"]


def test_a_500_carries_the_security_headers(station: RunningStation, monkeypatch: pytest.MonkeyPatch) -> None:
    def broken() -> None:
        raise RuntimeError("a bug in a route")

    monkeypatch.setattr(station.station.store, "missions", broken)
    r = httpx.get(station.base + "/api/v1/missions", timeout=5)
    assert r.status_code == 500
    assert r.headers["x-frame-options"] == "DENY" and r.headers["x-content-type-options"] == "nosniff"
    assert "frame-ancestors 'none'" in r.headers["content-security-policy"]
    assert r.headers["referrer-policy"] == "no-referrer"


def test_a_refused_websocket_handshake_carries_the_security_headers(station: RunningStation) -> None:
    with pytest.raises(InvalidStatus) as refused:
        connect(station.ws_url, additional_headers={"Origin": "http://evil.example"}, open_timeout=5)
    response = refused.value.response
    assert response.status_code == 403
    assert response.headers["X-Frame-Options"] == "DENY"
    assert response.headers["X-Content-Type-Options"] == "nosniff"
    assert b"not this station's" in response.body
