"""Browser tests: a real station with the embedded float-sim on a free port, driven from headless
system Chromium through Playwright. Screenshots of the main states go to artifacts/screenshots/."""

from __future__ import annotations

import os
import shlex
import subprocess
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import httpx
import pytest
from playwright.sync_api import Browser, Locator, Page, expect, sync_playwright

from float_station.testing import free_port, stop_process

REPO = Path(__file__).resolve().parents[2]
STATION_BIN = REPO / ".venv" / "bin" / "float-station"
SIM_BIN = Path(os.environ.get("FLOAT_SIM") or REPO / "build" / "float-sim")
CHROMIUM = os.environ.get("FLOAT_CHROMIUM", "/usr/bin/chromium")
SCREENSHOTS = REPO / "artifacts" / "screenshots"
# How long an assertion waits for the page before it fails (Playwright's default is 5 s). `make test`
# runs its files on parallel workers, so the page shares two cores with float-sims, stations and other
# Chromiums, and a page redrawing a whole mission's plot can take seconds to answer a click. The
# assertions still wait on the page's state, never a fixed time; those that give their own timeout keep it.
expect.set_options(timeout=15_000)
# As fast as the simulated float still flies the mission correctly; a mission is 4-10 min of float time.
SIM_SPEED = float(os.environ.get("FLOAT_BROWSER_SIM_SPEED", "40"))
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


@dataclass
class Station:
    port: int
    db: Path
    log: Path
    sim: Path = SIM_BIN
    speed: float = SIM_SPEED
    process: subprocess.Popen[bytes] | None = None

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def command(self) -> list[str]:
        return [
            str(STATION_BIN),
            "--port",
            str(self.port),
            "--sim-speed",
            f"{self.speed:g}",
            "--db",
            str(self.db),
        ]

    def environment(self) -> dict[str, str]:
        return {**os.environ, "FLOAT_SIM": str(self.sim)}

    def start(self) -> None:
        cmd, env = self.command(), self.environment()
        with self.log.open("ab") as log:
            self.process = subprocess.Popen(cmd, cwd=REPO, env=env, stdout=log, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                pytest.fail(f"float-station exited with {self.process.returncode}:\n{self.log.read_text()}")
            try:
                if httpx.get(f"{self.url}/api/v1/status", timeout=1).status_code == 200:
                    return
            except httpx.HTTPError:
                pass
            time.sleep(0.1)
        self.stop()
        pytest.fail(f"float-station did not answer on {self.url} within 30 s:\n{self.log.read_text()}")

    def stop(self) -> None:
        if self.process is None:
            return
        stop_process(self.process, 10)
        self.process = None

    def api(self, method: str, path: str, **kwargs: object) -> httpx.Response:
        return httpx.request(method, f"{self.url}/api/v1{path}", timeout=30, **kwargs)  # type: ignore[arg-type]


@contextmanager
def started_stations(
    tmp_path: Path, kind: type[Any] = Station, name: str = "station"
) -> Iterator[Callable[..., Any]]:
    """``start(sim, speed, **attributes)`` starts a station of ``kind`` on a free port with its own
    database and log under ``tmp_path``; every one started is stopped at the end."""
    started: list[Station] = []

    def start(sim: Path, speed: float, **attributes: object) -> Station:
        n = len(started)
        s = kind(free_port(), tmp_path / f"{name}{n}.sqlite3", tmp_path / f"{name}{n}.log", sim, speed)
        for key, value in attributes.items():
            setattr(s, key, value)
        s.start()
        started.append(s)
        return s

    try:
        yield start
    finally:
        for s in started:
            s.stop()


@pytest.fixture
def start_station(tmp_path: Path) -> Iterator[Callable[..., Station]]:
    """Starts a station on a free port; ``sim_args`` are appended to float-sim's command line (faults,
    scenario settings) through a small wrapper, so station and simulator stay the real programs."""
    for needed, how in ((STATION_BIN, "pip install -e ."), (SIM_BIN, "cmake --build build")):
        if not needed.exists():
            pytest.fail(f"{needed} is missing; build it first ({how})")
    with started_stations(tmp_path) as start_one:

        def start(*sim_args: str, speed: float = SIM_SPEED) -> Station:
            sim = SIM_BIN
            if sim_args:
                sim = tmp_path / "float-sim-with-args"
                sim.write_text(f'#!/bin/sh\nexec {shlex.quote(str(SIM_BIN))} "$@" {shlex.join(sim_args)}\n')
                sim.chmod(0o755)
            return start_one(sim, speed)

        yield start


@pytest.fixture
def station(start_station: Callable[..., Station]) -> Station:
    return start_station()


@pytest.fixture(scope="session")
def browser() -> Iterator[Browser]:
    if not Path(CHROMIUM).exists():
        pytest.fail(f"{CHROMIUM} is missing: apt-get install -y chromium")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS)
        yield b
        b.close()


@pytest.fixture
def page(browser: Browser, station: Station) -> Iterator[Page]:
    context = browser.new_context(viewport={"width": 1366, "height": 900}, accept_downloads=True)
    pg = context.new_page()
    errors: list[str] = []
    pg.on("pageerror", lambda e: errors.append(str(e)))
    pg.goto(station.url + "/")
    yield pg
    context.close()
    assert not errors, f"uncaught errors in the page: {errors}"


def screenshot(target: Page | Locator, name: str) -> Path:
    """A whole page (full length) or one element, into artifacts/screenshots/NAME.png."""
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    path = SCREENSHOTS / f"{name}.png"
    if isinstance(target, Page):
        target.screenshot(path=str(path), full_page=True)
    else:
        # The sticky status bar would cover the top of an element scrolled into view.
        # Through the CSSOM: the page's CSP (default-src 'self') refuses an injected <style>.
        target.page.evaluate(
            "document.getElementById('status-bar')?.style.setProperty('position', 'static', 'important')"
        )
        target.screenshot(path=str(path))
    return path
