"""The status bar says HIL while the float's depth is simulated (issue 17): float-sim on a dry bench,
ESPA switched with SIM_ON on its own console (float-sim's --espa-tcp-port), the real station."""

from __future__ import annotations

import socket
import time
from collections.abc import Callable

import pytest
from playwright.sync_api import Page, expect

from .conftest import Station, free_port, screenshot

pytestmark = pytest.mark.browser

FLOAT_READY_MS = 20_000


@pytest.fixture
def espa_port() -> int:
    return free_port()


@pytest.fixture
def station(start_station: Callable[..., Station], espa_port: int) -> Station:
    return start_station("--dry-bench", "--espa-tcp-port", str(espa_port))


def espa_console(port: int, line: str, expect_prefix: str, timeout: float = 20.0) -> None:
    """Types a line on ESPA's USB console and waits for a reply line starting with the prefix."""
    deadline = time.monotonic() + timeout
    with socket.create_connection(("127.0.0.1", port), timeout=5) as s:
        s.sendall(line.encode() + b"\r\n")
        buf = b""
        while time.monotonic() < deadline:
            s.settimeout(max(0.05, deadline - time.monotonic()))
            try:
                chunk = s.recv(65536)
            except TimeoutError:
                continue
            if not chunk:
                break
            buf += chunk
            if any(x.decode(errors="replace").startswith(expect_prefix) for x in buf.split(b"\n")):
                return
    raise AssertionError(f"ESPA console: no {expect_prefix!r} after {line!r}; got {buf[-400:]!r}")


def test_status_bar_shows_hil_while_the_depth_is_simulated(
    page: Page, station: Station, espa_port: int
) -> None:
    depth = page.locator("#status-bar [data-field=hil]")
    expect(page.locator("#status-bar [data-field=state]")).to_have_text("CONNECTED", timeout=FLOAT_READY_MS)
    expect(depth).to_have_text("Bar02")
    espa_console(espa_port, "SIM_ON", "# HIL on: depth is SIMULATED")
    expect(depth).to_have_text("HIL · simulated", timeout=10_000)
    expect(depth).to_have_attribute("data-tone", "warn")
    expect(page.locator("#status-line")).to_contain_text("| HIL")
    screenshot(page, "hil-status-bar")
    espa_console(espa_port, "SIM_OFF", "# HIL off")
    expect(depth).to_have_text("Bar02", timeout=10_000)
