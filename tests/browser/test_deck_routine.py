"""The deck routine as the team sees it: the boot homing shown as homing (no foreign-command banner,
GO held until it is done), and the dive as a timeline while the radio is silent under water (no
alarm for the expected silence)."""

from __future__ import annotations

import re
from collections.abc import Callable

import pytest
from playwright.sync_api import Browser, Page, expect

from .conftest import Station, screenshot
from .test_dashboard import confirm_and_send, name_the_team, wait_for_idle_float

pytestmark = [pytest.mark.browser, pytest.mark.long_pole(60)]

RECORD_BANNER = """() => {
    const banner = document.getElementById("consistency");
    window.bannerTexts = [];
    const note = () => { if (!banner.hidden) window.bannerTexts.push(banner.textContent); };
    new MutationObserver(note)
        .observe(banner, {attributes: true, childList: true, subtree: true, characterData: true});
    note();
}"""


def _open(browser: Browser, station: Station) -> Page:
    page = browser.new_context(viewport={"width": 1366, "height": 900}).new_page()
    page.goto(station.url + "/")
    page.evaluate(RECORD_BANNER)
    return page


def test_the_boot_homing_is_shown_as_homing_and_holds_go(
    browser: Browser, start_station: Callable[..., Station]
) -> None:
    # At the real pace: the ~28 s homing outlasts the page's start even on a loaded machine.
    station = start_station(speed=1.0)
    page = _open(browser, station)
    in_flight = page.locator("#status-bar [data-field=command]")
    expect(in_flight).to_contain_text(
        re.compile(r"Homing the syringe after boot: \d+ s of about \d+ s"), timeout=15_000
    )
    expect(page.locator("#primary-commands button[data-command=GO]")).to_be_disabled()
    expect(page.locator("#primary-commands button[data-command=STOP]")).to_be_enabled()
    expect(page.locator("#command-heading")).to_contain_text("the float is homing")
    screenshot(page, "01b-boot-homing")
    wait_for_idle_float(page)
    expect(in_flight).to_have_text("none")
    expect(page.locator("#primary-commands button[data-command=GO]")).to_be_enabled()
    banners = page.evaluate("window.bannerTexts")
    assert not [b for b in banners if "did not send" in b], banners
    page.context.close()


def test_the_dive_is_a_timeline_and_the_silence_under_water_no_alarm(
    browser: Browser, start_station: Callable[..., Station]
) -> None:
    station = start_station(speed=10.0)
    page = _open(browser, station)
    wait_for_idle_float(page)
    page.evaluate(RECORD_BANNER)
    page.evaluate(
        """() => {
            const cell = document.querySelector("#status-bar [data-field=link]");
            window.linkTexts = [];
            new MutationObserver(() => window.linkTexts.push(cell.textContent))
                .observe(cell, {childList: true, characterData: true, subtree: true});
        }"""
    )
    name_the_team(page)  # the station refuses GO with the placeholder EX01
    confirm_and_send(page, "GO")
    dive = page.locator("#dive")
    expect(dive).to_be_visible(timeout=10_000)
    expect(page.locator("#dive-text")).to_contain_text(
        re.compile(
            r"\d:\d\d elapsed: (descending to the deep hold|holding deep) \(profile 1\), predicted; "
            r"back at the surface in about \d:\d\d"
        )
    )
    expect(dive).to_have_attribute("data-leg", "hold_deep", timeout=30_000)
    link = page.locator("#status-bar [data-field=link]")
    expect(link).to_have_text("silent · under water (expected)", timeout=30_000)
    screenshot(page, "05c-dive-timeline")
    expect(dive).to_have_attribute("data-leg", "ascending", timeout=30_000)
    expect(dive).to_be_hidden(timeout=60_000)  # GO done: the float is back and idle with data
    assert page.locator("#dive").get_attribute("data-overdue") == "false"
    expect(link).to_have_text("CONN_OK", timeout=20_000)
    banners = page.evaluate("window.bannerTexts")
    assert not [b for b in banners if "link lost" in b or "did not send" in b], banners
    assert "CONN_LOST" not in page.evaluate("window.linkTexts"), "the silence was shown as an alarm"
    page.context.close()
