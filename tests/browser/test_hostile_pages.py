"""Issue 15 in real Chromium: a hostile page on another origin cannot frame the dashboard nor watch
through the user's browser over the WebSocket, a page on a rebound name (DNS rebinding: its own name
re-pointed at 127.0.0.1) gets nothing from the station, and the dashboard and /docs work under the
station's Content-Security-Policy.

Chromium's --host-resolver-rules makes evil.test and rebind.test resolve to 127.0.0.1, as an
attacker's DNS would; no packet leaves this machine."""

from __future__ import annotations

import threading
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any

import pytest
from playwright.sync_api import Browser, Page

from .conftest import CHROMIUM, CHROMIUM_ARGS, Station, free_port

HOSTILE_NAMES = ("evil.test", "rebind.test")


@pytest.fixture(scope="module")
def hostile_browser(browser: Browser) -> Iterator[Browser]:
    """A second Chromium (from the session's Playwright) whose resolver maps the hostile names."""
    rules = ",".join(f"MAP {name} 127.0.0.1" for name in HOSTILE_NAMES)
    b = browser.browser_type.launch(
        executable_path=CHROMIUM, headless=True, args=[*CHROMIUM_ARGS, f"--host-resolver-rules={rules}"]
    )
    yield b
    b.close()


@pytest.fixture
def evil_site(station: Station) -> Iterator[str]:
    """http://evil.test:PORT/: a page that frames the dashboard and opens the station's WebSocket."""
    html = f"""<!doctype html><title>evil</title>
<iframe id="victim" src="{station.url}/" width="800" height="600"></iframe>
<script>
window.wsResult = new Promise((resolve) => {{
  const ws = new WebSocket("ws://127.0.0.1:{station.port}/api/v1/ws");
  ws.onmessage = (e) => resolve("message: " + e.data.slice(0, 40));
  ws.onerror = () => resolve("error");
  ws.onclose = (e) => resolve("closed " + e.code);
  setTimeout(() => resolve("timeout"), 8000);
}});
</script>"""

    class Handler(BaseHTTPRequestHandler):
        def do_GET(self) -> None:  # noqa: N802 - http.server's name
            body = html.encode()
            self.send_response(200)
            self.send_header("Content-Type", "text/html")
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)

        def log_message(self, *args: Any) -> None:
            pass

    port = free_port()
    server = ThreadingHTTPServer(("127.0.0.1", port), Handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield f"http://evil.test:{port}/"
    server.shutdown()


def _violations(page: Page) -> None:
    page.add_init_script(
        "window.cspViolations = [];"
        "document.addEventListener('securitypolicyviolation',"
        " (e) => window.cspViolations.push(e.violatedDirective + ' ' + e.blockedURI));"
    )


def test_a_foreign_page_can_neither_frame_the_dashboard_nor_open_its_websocket(
    hostile_browser: Browser, station: Station, evil_site: str
) -> None:
    context = hostile_browser.new_context()
    page = context.new_page()
    try:
        page.goto(evil_site)
        page.wait_for_timeout(1500)  # the frame has had time to load, or to be refused
        victim = next(f for f in page.frames if f is not page.main_frame)
        loaded = victim.evaluate("() => !!document.querySelector('#status-bar')")
        assert not loaded, f"the dashboard loaded inside {evil_site} (frame at {victim.url})"
        ws_result = page.evaluate("window.wsResult")
        assert not ws_result.startswith("message"), f"the foreign page watched the station: {ws_result}"
    finally:
        context.close()


def test_a_rebound_name_gets_nothing_from_the_station(hostile_browser: Browser, station: Station) -> None:
    context = hostile_browser.new_context()
    page = context.new_page()
    try:
        rebound = f"http://rebind.test:{station.port}"
        response = page.goto(rebound + "/")
        assert response is not None and response.status == 403
        assert "--allow-host" in page.content()
        # A script on that page is same-origin with it: it must still not reach a route.
        got = page.evaluate(
            """async (base) => {
                const r = await fetch(base + "/api/v1/commands/DEBUG", {method: "POST"});
                const s = await fetch(base + "/api/v1/status");
                return [r.status, s.status];
            }""",
            rebound,
        )
        assert got == [403, 403]
        journal = station.api("GET", "/journal", params={"limit": 5000}).json()
        assert not any(j["direction"] == "tx" and j["text"] == "DEBUG" for j in journal)
    finally:
        context.close()


def test_the_dashboard_and_docs_work_under_the_content_security_policy(
    browser: Browser, station: Station
) -> None:
    context = browser.new_context()
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    _violations(page)
    try:
        response = page.goto(station.url + "/")
        assert response is not None
        assert (
            response.headers["content-security-policy"]
            == "default-src 'self'; img-src 'self' data:; frame-ancestors 'none'"
        )
        # The WebSocket (connect-src 'self') delivers the snapshot: the status bar shows the bridge.
        page.wait_for_function(
            "() => document.querySelector('#status-bar') && /CONNECTED|EXECUTING/.test("
            "document.querySelector('#status-bar').textContent)",
            timeout=30000,
        )
        assert page.evaluate("window.cspViolations") == []
        page.goto(station.url + "/docs")
        page.wait_for_selector(".opblock", timeout=30000)  # Swagger UI rendered the operations
        assert page.locator(".opblock").count() > 20
        assert page.evaluate("window.cspViolations") == []
        assert not errors, errors
    finally:
        context.close()
