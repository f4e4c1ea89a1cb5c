"""Issue 14 item 5 in headless Chromium against the real station and float-sim: the Simulator panel,
clearly marked, lists float-sim's drills; a radio drop injected from it cuts the float link the status
bar shows and ends from it; a bad value is refused before anything is sent; disruptive drills (ESPA
reset, unplugging ESPB's cable) ask first; the pace is set from it; with a real ESPB there is no panel;
a watch-only laptop sees the panel but cannot drill."""

from __future__ import annotations

import re
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import httpx
import pytest
from playwright.sync_api import Browser, Page, expect

from . import test_remote_control
from .conftest import SIM_SPEED, Station, free_port, screenshot
from .test_dashboard import wait_for_idle_float
from .test_remote_control import LanStation, needs_lan

pytestmark = pytest.mark.browser
lan_station = test_remote_control.lan_station  # the fixture: float-station --host 0.0.0.0 --token


def drills(station: Station) -> list[dict]:
    return station.api("GET", "/sim/drills").json()


def drill(page: Page, kind: str):  # noqa: ANN201 - a Playwright Locator
    return page.locator(f'#simulator-panel .sim-drill[data-kind="{kind}"]')


def test_radio_drop_from_the_panel_cuts_the_link_until_ended(page: Page, station: Station) -> None:
    wait_for_idle_float(page)
    panel = page.locator("#simulator-panel")
    expect(panel).to_be_visible()
    expect(panel.locator(".sim-badge")).to_have_text("float-sim · drills, not a real float")
    kinds = [d["kind"] for d in station.api("GET", "/sim").json()["drills"]]  # float-sim's own list
    assert len(kinds) == 10 and "profile_power_cut" in kinds
    expect(panel.locator(".sim-drill")).to_have_count(len(kinds))
    assert panel.locator(".sim-drill").evaluate_all("(rows) => rows.map((r) => r.dataset.kind)") == kinds
    expect(drill(page, "link_drop").locator(".sim-drill-label")).to_have_text("Radio drop")

    drill(page, "link_drop").locator("button", has_text="Inject").click()
    expect(drill(page, "link_drop")).to_have_attribute("data-active", "true")
    expect(page.locator("#sim-result")).to_have_text("Radio drop: sent")
    state = drill(page, "link_drop").locator(".sim-active")
    expect(state).to_have_text("active until ended")  # sent, then active as float-sim reports it
    # ESPB stops hearing the float: the status bar says so, as it would on deck.
    expect(page.locator("#status-bar [data-field=link]")).to_have_text("CONN_LOST", timeout=30_000)
    expect(page.locator("#log-list")).to_contain_text("fault link_drop injected")
    screenshot(page.locator("#simulator-panel"), "simulator-panel-radio-drop")
    drill(page, "link_drop").locator("button", has_text="End").click()
    expect(drill(page, "link_drop")).to_have_attribute("data-active", "false")
    expect(state).to_have_text("ended")
    expect(page.locator("#status-bar [data-field=link]")).to_have_text("CONN_OK", timeout=30_000)
    assert [d["command"] for d in drills(station)] == ["fault link_drop 0", "fault-end link_drop"]


def test_a_bad_value_is_refused_in_the_page_and_nothing_is_sent(page: Page, station: Station) -> None:
    sag = drill(page, "battery_sag")
    expect(sag).to_be_visible(timeout=30_000)
    sag.locator("input[aria-label*='volts']").fill("40")
    sag.locator("button", has_text="Inject").click()
    expect(page.locator("#sim-result")).to_contain_text("between 0 and 12")
    assert drills(station) == []
    sag.locator("input[aria-label*='duration']").fill("20")
    sag.locator("input[aria-label*='volts']").fill("1.5")
    sag.locator("button", has_text="Inject").click()
    expect(sag).to_have_attribute("data-active", "true")
    assert drills(station)[-1]["command"] == "fault battery_sag 20 1.5"


def test_disruptive_drills_ask_first(page: Page, station: Station) -> None:
    wait_for_idle_float(page)
    dialog = page.locator("#confirm-dialog")
    drill(page, "espa_reset").locator("button").first.click()
    expect(dialog).to_be_visible()
    expect(page.locator("#confirm-text")).to_contain_text("ESPA reset")
    page.locator("#confirm-cancel").click()
    expect(dialog).to_be_hidden()
    assert drills(station) == []  # cancelled: nothing reached float-sim

    page.locator("#sim-unplug").click()
    expect(dialog).to_be_visible()
    expect(page.locator("#confirm-ok")).to_have_text("Unplug")
    page.locator("#confirm-ok").click()
    expect(page.locator("#sim-serial-state")).to_have_text("serial cable UNPLUGGED")
    serial = page.locator("#status-bar [data-field=serial]")
    expect(serial).to_have_text("disconnected · reconnecting…", timeout=15_000)
    page.locator("#sim-replug").click()
    expect(page.locator("#sim-serial-state")).to_have_text("serial cable plugged in")
    expect(serial).to_have_text(re.compile(r"^open · \d+ reconnects?"), timeout=20_000)
    wait_for_idle_float(page)  # ESPB answers STATUS again through the replugged port
    assert [d["command"] for d in drills(station)] == ["unplug", "replug"]


def test_pace_from_the_panel(page: Page, station: Station) -> None:
    expect(page.locator("#simulator-panel")).to_be_visible(timeout=30_000)
    page.locator("#sim-pace").select_option("10")
    page.locator("#sim-pace-set").click()
    expect(page.locator("#simulator-panel")).to_have_attribute("data-speed", "10")
    assert station.api("GET", "/sim").json()["speed"] == 10


@dataclass
class RealEspbStation(Station):
    """The station told to use a real ESPB (none is plugged in: it keeps looking for it)."""

    serial: str = "/dev/float-station-test-no-such-espb"

    def command(self) -> list[str]:
        return [*super().command(), "--serial", self.serial]


@pytest.fixture
def real_espb_station(tmp_path: Path) -> Iterator[Station]:
    s = RealEspbStation(free_port(), tmp_path / "real.sqlite3", tmp_path / "real.log", speed=SIM_SPEED)
    s.start()
    yield s
    s.stop()


def test_no_panel_with_a_real_espb(browser: Browser, real_espb_station: Station) -> None:
    context = browser.new_context(viewport={"width": 1366, "height": 900})
    try:
        pg = context.new_page()
        pg.goto(real_espb_station.url + "/")
        expect(pg.locator("#status-bar [data-field=connection]")).to_have_text("online")
        time.sleep(1.0)  # the snapshot has arrived: the panel would have been built by now
        expect(pg.locator("#simulator-panel")).to_have_count(0)
        expect(pg.locator("#truth-toggle")).to_be_hidden()
        assert real_espb_station.api("GET", "/sim").status_code == 404
    finally:
        context.close()


@needs_lan
def test_a_watch_only_laptop_sees_the_panel_but_cannot_drill(
    browser: Browser, lan_station: Callable[..., LanStation]
) -> None:
    station = lan_station("drill-token-for-browser-tests")
    context = browser.new_context(viewport={"width": 1366, "height": 900})
    try:
        pg = context.new_page()
        pg.goto(station.url + "/")  # this machine's LAN address: the station sees another computer
        expect(pg.locator("#access-mode")).to_contain_text("Watch only", timeout=15_000)
        expect(pg.locator("#simulator-panel")).to_be_visible(timeout=30_000)
        expect(pg.locator("#simulator-panel")).to_have_class("panel wide simulator-panel watch-only")
        expect(drill(pg, "link_drop").locator("button", has_text="Inject")).to_be_disabled()
        # Even a script on that laptop, past the disabled button, is refused by the station.
        status = pg.evaluate(
            """async () => (await fetch('/api/v1/sim/faults', {method: 'POST',
                 headers: {'Content-Type': 'application/json'},
                 body: JSON.stringify({kind: 'link_drop'})})).status"""
        )
        assert status in (401, 403)
        # The refusal is journaled (who, what, why) and nothing reached float-sim.
        journal = httpx.get(station.local_url + "/api/v1/sim/drills", timeout=10).json()
        assert [(d["command"], d["ok"]) for d in journal] == [("POST /api/v1/sim/faults", False)], journal
    finally:
        context.close()
