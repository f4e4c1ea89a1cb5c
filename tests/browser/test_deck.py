"""Conditions on the pool deck: offline, a station restart, laptop and tablet screens, keyboard only."""

from __future__ import annotations

import re
from collections.abc import Callable

import pytest
from playwright.sync_api import Browser, Page, expect

from .conftest import Station, screenshot
from .test_dashboard import name_the_team, wait_for_idle_float

pytestmark = pytest.mark.browser


def test_everything_is_served_by_the_station(browser: Browser, station: Station) -> None:
    context = browser.new_context()
    page = context.new_page()
    urls: list[str] = []
    page.on("request", lambda r: urls.append(r.url))
    page.goto(station.url + "/")
    wait_for_idle_float(page)
    # Chart.js and the annotation plugin came from /vendor/ and work: both charts exist.
    assert page.evaluate("typeof Chart === 'function' && !!Chart.registry.plugins.get('annotation')")
    assert page.evaluate("!!Chart.getChart(document.querySelector('#mission-chart'))")
    foreign = [u for u in urls if not u.startswith((station.url, station.url.replace("http", "ws"), "data:"))]
    assert not foreign, f"requests outside the station (the deck is offline): {foreign}"
    assert any(u.endswith("/vendor/chart.js") for u in urls)
    context.close()


def test_station_restart_shows_reconnecting_and_stale_then_recovers(page: Page, station: Station) -> None:
    wait_for_idle_float(page)
    # Record every text the connection field shows from now on.
    page.evaluate(
        """() => {
            const cell = document.querySelector("#status-bar [data-field=connection]");
            window.connectionTexts = [];
            new MutationObserver(() => window.connectionTexts.push(cell.textContent))
                .observe(cell, {childList: true, characterData: true, subtree: true});
        }"""
    )
    station.stop()
    connection = page.locator("#status-bar [data-field=connection]")
    expect(connection).to_contain_text("reconnecting", timeout=10_000)
    # What ESPB reported before is still shown, but marked stale.
    expect(page.locator("#status-bar [data-field=state]")).to_have_class(re.compile(r"\bstale\b"))
    expect(page.locator("#status-line")).to_contain_text("stale")
    screenshot(page, "09-reconnecting")
    # The retry delay doubles from 0.5 s and stops growing at 5 s (after 0.5 + 1 + 2 + 4 s of retries).
    expect(connection).to_have_text("reconnecting (5.0 s)", timeout=15_000)
    page.wait_for_timeout(6_000)
    texts = page.evaluate("window.connectionTexts")
    delays = [float(d) for t in texts for d in re.findall(r"reconnecting \(([\d.]+) s\)", t)]
    distinct = [d for i, d in enumerate(delays) if i == 0 or d != delays[i - 1]]
    assert distinct[:5] == [0.5, 1.0, 2.0, 4.0, 5.0], texts
    assert max(delays) == 5.0

    station.start()
    # Backoff is capped at 5 s, so the page is back within a few retries.
    expect(connection).to_have_text("online", timeout=20_000)
    wait_for_idle_float(page)
    expect(page.locator("#status-bar [data-field=state]")).not_to_have_class(re.compile(r"\bstale\b"))


@pytest.mark.parametrize(
    ("name", "width", "height"),
    [("laptop", 1366, 768), ("tablet-portrait", 820, 1180), ("tablet-landscape", 1180, 820)],
)
def test_fits_laptop_and_tablet_screens(
    browser: Browser, station: Station, name: str, width: int, height: int
) -> None:
    context = browser.new_context(viewport={"width": width, "height": height})
    page = context.new_page()
    page.goto(station.url + "/")
    wait_for_idle_float(page)
    assert page.evaluate("document.documentElement.scrollWidth <= window.innerWidth"), "page scrolls sideways"
    # GO and STOP are on the first screen, without scrolling.
    for command in ("GO", "STOP"):
        box = page.locator(f"#primary-commands button[data-command={command}]").bounding_box()
        assert box is not None and box["y"] + box["height"] <= height, (command, box)
        assert box["height"] >= 44, "touch targets are at least 44 px high"
    screenshot(page, f"10-{name}")
    context.close()


def test_go_from_the_keyboard(page: Page, station: Station) -> None:
    wait_for_idle_float(page)
    name_the_team(page)  # the station refuses GO with the placeholder EX01
    page.reload()  # the keyboard walk starts from the top of a fresh page
    wait_for_idle_float(page)
    page.keyboard.press("Tab")
    expect(page.locator(".skip-link")).to_be_focused()
    page.keyboard.press("Enter")
    page.keyboard.press("Tab")
    go = page.locator("#primary-commands button[data-command=GO]")
    expect(go).to_be_focused()
    page.keyboard.press("Enter")
    # GO asks first; the dialog opens on Cancel (the safe answer), Tab reaches "Send GO".
    expect(page.locator("#confirm-dialog")).to_be_visible()
    expect(page.locator("#confirm-cancel")).to_be_focused()
    page.keyboard.press("Tab")
    expect(page.locator("#confirm-ok")).to_be_focused()
    page.keyboard.press("Enter")
    expect(page.locator("#command-result")).to_contain_text("GO_RECVD")


def test_low_battery_and_lost_link_are_shown(browser: Browser, start_station: Callable[..., Station]) -> None:
    # A sagging battery (1.0 V below its charge, under 12.0 V) from boot, and the radio link cut at 40 s.
    station = start_station("--fault", "battery_sag@0:100000:1.0", "--fault", "link_drop@40:100000")
    context = browser.new_context()
    page = context.new_page()
    page.goto(station.url + "/")
    battery = page.locator("#status-bar [data-field=battery]")
    expect(battery).to_have_text(re.compile(r"^1[01]\.\d\d V LOW$"), timeout=20_000)
    expect(battery).to_have_attribute("data-tone", "bad")
    screenshot(page, "11-low-battery")
    # Once ESPB's probe finds no float, the link turns CONN_LOST and the station warns that ESPB's
    # cached state may be wrong.
    expect(page.locator("#status-bar [data-field=link]")).to_have_text("CONN_LOST", timeout=30_000)
    expect(page.locator("#consistency")).to_be_visible()
    expect(page.locator("#consistency")).to_contain_text("CONN_LOST")
    screenshot(page, "12-link-lost")
    context.close()
