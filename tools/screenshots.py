"""`make screenshots`: the README's deck routine flown on float-sim in headless Chromium, one picture
per step, written to docs/img/NN-step.png (quantized to 128 colours so the repository stays small).

Starts `float-station` on a free port with its own database, float-sim at the real pace: once the page
is up, float-sim's ESPA reset drill powers the float up again, so its ~28 s boot homing is there to be
seen whatever the machine's load; then --speed (default 10x) for the mission. Drives the system
Chromium through Playwright (no browser download) and stops everything it started.
Usage: .venv/bin/python tools/screenshots.py [--speed N]
"""

from __future__ import annotations

import argparse
import io
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import httpx
from PIL import Image
from playwright.sync_api import Locator, Page, expect, sync_playwright

from float_station.testing import free_port, stop_process

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "img"
STATION = Path(sys.executable).parent / "float-station"
CHROMIUM = os.environ.get("FLOAT_CHROMIUM", "/usr/bin/chromium")
VIEWPORT = {"width": 1280, "height": 800}


def save(target: Page | Locator, name: str) -> None:
    png = target.screenshot()
    img = Image.open(io.BytesIO(png)).convert("RGB").quantize(colors=128, method=Image.Quantize.MEDIANCUT)
    path = OUT / f"{name}.png"
    img.save(path, optimize=True)
    print(f"{path.relative_to(ROOT)}: {path.stat().st_size // 1024} KiB")


def idle(page: Page) -> None:
    """The float idle at the surface and no command of ours running (homing over, clock set)."""
    expect(page.locator("#status-bar [data-field=state]")).to_have_text(
        re.compile(r"^CONNECTED(_W_DATA)?$"), timeout=120_000
    )
    expect(page.locator("#command-panel")).to_have_attribute("data-in-flight", "", timeout=120_000)


def routine(page: Page, base: str, speed: float) -> None:
    page.goto(base + "/")
    idle(page)
    # 1-2: the dashboard while the float homes its syringe after a power-up (ESPA reset at the surface).
    drill = {"kind": "espa_reset", "duration_s": 0}
    httpx.post(base + "/api/v1/sim/faults", json=drill, timeout=30).raise_for_status()
    expect(page.locator("#status-bar [data-field=command]")).to_contain_text("Homing", timeout=30_000)
    save(page, "01-homing")
    httpx.post(base + "/api/v1/sim/speed", json={"speed": speed}, timeout=30).raise_for_status()
    # 3: idle at the surface.
    idle(page)
    expect(page.locator("#status-bar [data-field=link]")).to_have_text("CONN_OK", timeout=30_000)
    save(page, "02-ready")
    # 4: the float's stored profile in the Float panel.
    page.locator("#float-read").click()
    expect(page.locator("#float-hash")).not_to_have_text("not read", timeout=60_000)
    panel = page.locator("#float-panel")
    panel.scroll_into_view_if_needed()
    save(panel, "03-float-profile")
    # 5: GO asks first.
    page.locator("#primary-commands button[data-command=GO]").click()
    expect(page.locator("#confirm-dialog")).to_be_visible()
    save(page, "04-go")
    page.locator("#confirm-ok").click()
    # 6: the dive, radio silent under water.
    expect(page.locator("#status-bar [data-field=link]")).to_have_text(
        "silent · under water (expected)", timeout=60_000
    )
    expect(page.locator("#dive")).to_have_attribute("data-leg", "hold_deep", timeout=60_000)
    page.locator("#status-bar").scroll_into_view_if_needed()
    save(page, "05-dive")
    # 7: back with data, LISTENING.
    expect(page.locator("#status-bar [data-field=state]")).to_have_text("CONNECTED_W_DATA", timeout=600_000)
    idle(page)
    page.locator("#primary-commands button[data-command=LISTENING]").click()
    view = page.locator("#mission-view")
    expect(view).to_have_attribute("data-mission-id", re.compile(r"^\d+$"), timeout=120_000)
    expect(page.locator("#verdict")).to_contain_text("PASS", timeout=30_000)
    view.scroll_into_view_if_needed()
    time.sleep(1)  # Chart.js animates the plot in: let it settle before the picture
    save(view, "06-mission")
    # 9: the judges' page.
    page.goto(base + "/judge/")
    expect(page.locator("body")).to_contain_text("PASS", timeout=30_000)
    time.sleep(1)
    save(page, "07-judge")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--speed", type=float, default=10.0, help="float-sim's pace after the homing (default 10x)"
    )
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="float-screenshots-") as tmp:
        port = free_port()
        base = f"http://127.0.0.1:{port}"
        cmd = [
            str(STATION),
            "--port",
            str(port),
            "--sim-speed",
            "1",
            "--db",
            f"{tmp}/s.sqlite3",
        ]
        log = open(Path(tmp) / "station.log", "wb")  # noqa: SIM115 (closed below)
        station = subprocess.Popen(cmd, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT)
        try:
            deadline = time.monotonic() + 120  # a loaded machine starts it slowly
            while True:
                try:
                    httpx.get(base + "/api/v1/status", timeout=1).raise_for_status()
                    break
                except httpx.HTTPError:
                    if station.poll() is not None or time.monotonic() > deadline:
                        raise SystemExit((Path(tmp) / "station.log").read_text()) from None
                    time.sleep(0.1)
            with sync_playwright() as p:
                browser = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=["--no-sandbox"])
                try:
                    routine(browser.new_context(viewport=VIEWPORT).new_page(), base, args.speed)
                finally:
                    browser.close()
        finally:
            stop_process(station, 10)
            log.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
