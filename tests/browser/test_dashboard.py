"""The dashboard against a real station and the simulated float: the walking skeleton's GO path."""

from __future__ import annotations

import re
import time

import pytest
from playwright.sync_api import Page, expect

from float_station.testing import TEAM_COMPANY

from .conftest import Station, screenshot

pytestmark = pytest.mark.browser

# The float answers STATUS through ESPB once float-sim is up; the first heartbeats take a moment.
FLOAT_READY_MS = 20_000


def wait_for_idle_float(page: Page, timeout_ms: float = FLOAT_READY_MS) -> None:
    expect(page.locator("#status-bar [data-field=state]")).to_have_text(
        re.compile(r"^CONNECTED(_W_DATA)?$"), timeout=timeout_ms
    )
    expect(page.locator("#status-bar [data-field=connection]")).to_have_text("online")
    # The station sets the float's clock to UTC by itself once it finds the float idle: let it finish.
    deadline = time.monotonic() + FLOAT_READY_MS / 1000
    while time.monotonic() < deadline:
        status = page.evaluate("fetch('/api/v1/status').then((r) => r.json())")
        if status["command"] is None and not (
            status["clock_sync"]["enabled"] and status["clock_sync"]["needed"]
        ):
            break
        time.sleep(0.1)
    expect(page.locator("#command-panel")).to_have_attribute("data-in-flight", "")


def name_the_team(page: Page, company: str = TEAM_COMPANY) -> None:
    """The deck routine's step before GO: the team's company number in the pre-GO checklist (Set sends
    COMPANY_SET and reads the float back); the station refuses GO with the placeholder EX01."""
    page.locator("#company-input").fill(company)
    page.locator("#company-set").click()
    expect(page.locator("#pre-go-items [data-item=company]")).to_have_attribute(
        "data-state", "ok", timeout=20_000
    )
    expect(page.locator("#pre-go-items [data-item=company]")).to_contain_text(company)
    expect(page.locator("#command-panel")).to_have_attribute("data-in-flight", "", timeout=10_000)


def confirm_and_send(page: Page, name: str) -> None:
    """Clicks command NAME's button and agrees in the confirmation dialog the panel opens for it."""
    page.locator(f"button[type=submit][data-command={name}]").first.click()
    dialog = page.locator("#confirm-dialog")
    expect(dialog).to_be_visible()
    expect(dialog).to_have_attribute("data-command", name)
    page.locator("#confirm-ok").click()


def test_page_shows_status_line_from_the_bridge(page: Page, station: Station) -> None:
    wait_for_idle_float(page)
    line = station.api("GET", "/status").json()["bridge"]["line"]
    # The raw five-field STATUS line, as ESPB sent it.
    expect(page.locator("#status-line")).to_contain_text(re.compile(r"^\S+ \| AUTO_MODE_(YES|NO) \| CONN_"))
    assert line.split(" | ")[0] in page.locator("#status-line").inner_text()
    expect(page.locator("#status-bar [data-field=link]")).to_have_text("CONN_OK")
    expect(page.locator("#status-bar [data-field=battery]")).to_have_text(re.compile(r"^\d+\.\d\d V"))


def test_go_click_shows_go_recvd(page: Page, station: Station) -> None:
    wait_for_idle_float(page)
    screenshot(page, "01-idle")
    go = page.locator("#primary-commands button[data-command=GO]")
    expect(go).to_be_enabled()
    name_the_team(page)  # the station refuses GO with the placeholder EX01
    confirm_and_send(page, "GO")
    # The acceptance reply in the command result and, as ESPB sent it, in the event log.
    expect(page.locator("#command-result")).to_contain_text("GO_RECVD")
    expect(page.locator("#log-list li.log-rx", has_text="GO_RECVD")).to_have_count(1)
    expect(page.locator("#status-bar [data-field=command]")).to_contain_text("GO")
    screenshot(page, "02-go-executing")


def test_send_package_adds_live_depth_points(page: Page, station: Station) -> None:
    wait_for_idle_float(page)
    live = page.locator("#live-view")
    send = page.locator("button[type=submit][data-command=SEND_PACKAGE]")
    for expected in ("1", "2"):
        expect(send).to_be_enabled(timeout=10_000)
        send.click()
        expect(live).to_have_attribute("data-points", expected)
    points = page.evaluate(
        "Chart.getChart(document.querySelector('#live-chart')).data.datasets[0].data.map((p) => p.y)"
    )
    # The float rests at the surface before a mission: top of the float within a few centimetres of 0.
    assert len(points) == 2 and all(-0.2 < y < 0.3 for y in points), points
    expect(page.locator("#log-list li.log-rx", has_text='"type":"live"')).to_have_count(2)
