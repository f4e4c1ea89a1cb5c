"""The dashboard shows a pulled USB cable: the real station process on float-sim's pty (given by its
by-id style link, as a user gives /dev/serial/by-id/...); float-sim unplugs and replugs ESPB's port and
the status bar says the link is down and reconnecting, then open again with the reconnect counted."""

from __future__ import annotations

import subprocess
import time
from collections.abc import Iterator
from pathlib import Path

import faults_serial
import httpx
import pytest
from playwright.sync_api import Browser, expect

from float_station.testing import stop_process

from .conftest import REPO, SIM_BIN, STATION_BIN, free_port, screenshot

pytestmark = [pytest.mark.browser, pytest.mark.sim, pytest.mark.timeout(120)]

REPLUGS = 3


@pytest.fixture
def sim(tmp_path: Path) -> Iterator[object]:
    if not SIM_BIN.exists():
        pytest.fail(f"{SIM_BIN} is missing; build it first (cmake --build build)")
    s = faults_serial.PluggableSim(tmp_path, speed=10)
    yield s
    s.close()


@pytest.fixture
def station_url(sim: object, tmp_path: Path) -> Iterator[str]:
    port = free_port()
    log = tmp_path / "station.log"
    cmd = [str(STATION_BIN), "--serial", str(sim.link), "--port", str(port)]  # type: ignore[attr-defined]
    cmd += ["--db", str(tmp_path / "station.sqlite3"), "--status-poll", "0.5"]
    with log.open("ab") as out:
        proc = subprocess.Popen(cmd, cwd=REPO, stdout=out, stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 30
        while True:
            if proc.poll() is not None:
                pytest.fail(f"float-station exited with {proc.returncode}:\n{log.read_text()}")
            try:
                if httpx.get(f"{url}/api/v1/status", timeout=1).json()["serial"]["connected"]:
                    break
            except (httpx.HTTPError, ValueError, KeyError):
                pass
            if time.monotonic() > deadline:
                pytest.fail(f"float-station did not connect to {sim.link} within 30 s:\n{log.read_text()}")  # type: ignore[attr-defined]
            time.sleep(0.1)
        yield url
    finally:
        stop_process(proc, 10)


def test_status_bar_shows_the_cable_pulled_and_each_reconnect(
    browser: Browser, sim: object, station_url: str
) -> None:
    context = browser.new_context(viewport={"width": 1366, "height": 900})
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    try:
        page.goto(station_url + "/")
        cell = page.locator('#status-fields [data-field="serial"]')
        expect(cell).to_have_text("open", timeout=15000)
        for n in range(1, REPLUGS + 1):
            sim.unplug()  # type: ignore[attr-defined]
            expect(cell).to_contain_text("reconnecting", timeout=15000)
            expect(cell).to_have_attribute("data-tone", "bad")
            if n == 1:
                screenshot(page.locator("#status-bar"), "30-serial-reconnecting")
            sim.replug(new_name=n % 2 == 1)  # type: ignore[attr-defined]
            expect(cell).to_contain_text(f"open · {n} reconnect", timeout=15000)
            expect(cell).to_contain_text("(last ")
            expect(cell).to_have_attribute("data-tone", "ok")
        screenshot(page.locator("#status-bar"), "31-serial-reconnected")
        # the station's own count agrees with what the page shows
        body = httpx.get(f"{station_url}/api/v1/status", timeout=5).json()["serial"]
        assert body["reconnects"] == REPLUGS and body["disconnects"] == REPLUGS
        # a page opened now starts from the station's count (the snapshot), not from zero
        fresh = context.new_page()
        fresh.goto(station_url + "/")
        expect(fresh.locator('#status-fields [data-field="serial"]')).to_contain_text(
            f"open · {REPLUGS} reconnects", timeout=15000
        )
    finally:
        context.close()
    assert not errors, f"uncaught errors in the page: {errors}"
