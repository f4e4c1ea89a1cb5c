"""The guided deck routine, flown whole on float-sim from the page (issue 23 items 1, 2, 3, 6): the boot
homing shown as homing with no foreign-command banner; the pre-GO checklist holding GO while the
company number is the placeholder and passing once it is set; the dive as a timeline with no alarm
for the silence under water; the float back at the surface downloaded without asking, the judges'
page following; a page opened afterwards starting with the event log so far."""

from __future__ import annotations

import re
from collections.abc import Callable

import pytest
from playwright.sync_api import Browser, Page, expect

from float_station.testing import TEAM_COMPANY

from .conftest import Station, screenshot
from .test_dashboard import wait_for_idle_float
from .test_deck_routine import RECORD_BANNER

pytestmark = [pytest.mark.browser, pytest.mark.long_pole(50)]

MISSION_SPEED = 20.0  # after the homing (watched at the real pace): the mission in ~15 s of wall time


def _page(browser: Browser, url: str) -> Page:
    page = browser.new_context(viewport={"width": 1366, "height": 900}).new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.errors = errors  # type: ignore[attr-defined]
    page.goto(url)
    return page


def test_the_guided_run_from_homing_to_the_automatic_download(
    browser: Browser, start_station: Callable[..., Station]
) -> None:
    station = start_station(speed=1.0)  # the ~28 s homing at the real pace, so the page sees it
    page = _page(browser, station.url + "/")
    page.evaluate(RECORD_BANNER)
    items = page.locator("#pre-go-items")
    go = page.locator("#primary-commands button[data-command=GO]")

    # Start: homing, said as such in the status bar and the checklist; GO waits.
    expect(page.locator("#status-bar [data-field=command]")).to_contain_text(
        re.compile(r"Homing the syringe after boot"), timeout=15_000
    )
    expect(items.locator("[data-item=homed]")).to_have_attribute("data-state", "wait")
    expect(items.locator("[data-item=homed]")).to_contain_text("homing the syringe after boot")
    expect(go).to_be_disabled()
    # The whole boot homing at the real pace (~28 s; longer with the cores shared): more than the
    # usual wait for an idle float, which starts after a homing at speed.
    wait_for_idle_float(page, timeout_ms=60_000)
    expect(items.locator("[data-item=homed]")).to_have_attribute("data-state", "ok")
    expect(items.locator("[data-item=link]")).to_have_attribute("data-state", "ok")
    expect(items.locator("[data-item=battery]")).to_have_attribute("data-state", "ok")
    expect(items.locator("[data-item=utc]")).to_have_attribute("data-state", "ok", timeout=10_000)
    assert not [b for b in page.evaluate("window.bannerTexts") if "did not send" in b]
    station.api("POST", "/sim/speed", json={"speed": MISSION_SPEED}).raise_for_status()

    # The checklist reads the float: the factory's EX01 holds GO, and says what to do.
    page.locator("#pre-go-read").click()
    company = items.locator("[data-item=company]")
    expect(company).to_have_attribute("data-state", "bad", timeout=20_000)
    expect(company).to_contain_text("EX01 is MATE's example")
    expect(page.locator("#pre-go-verdict")).to_contain_text("GO held")
    expect(go).to_be_disabled()
    expect(go).to_have_attribute("title", re.compile("held by the checklist"))
    expect(items.locator("[data-item=targets]")).to_have_attribute("data-state", "ok")
    screenshot(page, "04b-checklist-company-placeholder")
    # The station refuses it too, naming how to set it.
    refused = station.api("POST", "/commands/GO")
    assert refused.status_code == 409 and "COMPANY_SET" in refused.json()["detail"], refused.text

    # The team's number set from the checklist: it passes, and GO's dialog names it with the profile.
    page.locator("#company-input").fill(TEAM_COMPANY)
    page.locator("#company-set").click()
    expect(company).to_have_attribute("data-state", "ok", timeout=20_000)
    expect(company).to_contain_text(TEAM_COMPANY)
    expect(page.locator("#pre-go-verdict")).not_to_contain_text("GO held")
    expect(page.locator("#command-panel")).to_have_attribute("data-in-flight", "", timeout=10_000)
    expect(go).to_be_enabled()
    expect(page.locator("#auto-download-switch")).to_be_checked()
    screenshot(page, "04c-checklist-ready")

    judge = _page(browser, station.url + "/judge/")
    page.evaluate(
        """() => {
            const cell = document.querySelector("#status-bar [data-field=link]");
            window.linkTexts = [];
            new MutationObserver(() => window.linkTexts.push(cell.textContent))
                .observe(cell, {childList: true, characterData: true, subtree: true});
        }"""
    )
    go.click()
    expect(page.locator("#confirm-text")).to_contain_text(f"Company {TEAM_COMPANY} · float profile ")
    page.locator("#confirm-ok").click()
    expect(page.locator("#command-result")).to_contain_text("GO_RECVD", timeout=10_000)

    # The dive: a timeline, and the silence under water is no alarm.
    expect(page.locator("#dive")).to_be_visible(timeout=10_000)
    expect(page.locator("#dive-text")).to_contain_text("elapsed")
    expect(page.locator("#status-bar [data-field=link]")).to_have_text(
        "silent · under water (expected)", timeout=30_000
    )
    expect(judge.locator("#judge-verdict")).to_contain_text("mission in progress", timeout=10_000)
    expect(page.locator("#auto-download-text")).to_have_attribute("data-state", "waiting")

    # Back at the surface with data: downloaded without asking, and said when done.
    auto = page.locator("#auto-download-text")
    expect(auto).to_have_attribute("data-state", re.compile("downloading|done"), timeout=120_000)
    screenshot(page, "07b-automatic-download")
    expect(auto).to_have_attribute("data-state", "done", timeout=120_000)
    expect(auto).to_contain_text(re.compile(r"mission \d+ downloaded"))
    expect(page.locator("#log-list")).to_contain_text(re.compile(r"automatic download done: mission #\d+"))
    mission_id = int(re.search(r"mission (\d+) downloaded", auto.inner_text()).group(1))  # type: ignore[union-attr]
    stored = station.api("GET", f"/missions/{mission_id}").json()
    assert stored["complete"] and stored["company_number"] == TEAM_COMPANY, stored
    sent = [
        j["text"]
        for j in station.api("GET", "/journal", params={"limit": 5000}).json()
        if j["direction"] == "tx"
    ]
    assert sent.count("LISTENING") == 1 and sent.index("LISTENING") > sent.index("GO"), (
        "the station asked itself"
    )
    assert "CONN_LOST" not in page.evaluate("window.linkTexts"), (
        "the silence under water was shown as an alarm"
    )
    banners = page.evaluate("window.bannerTexts")
    assert not [b for b in banners if "link lost" in b or "did not send" in b], banners

    # The judges' page followed the same events to the stored mission.
    expect(judge.locator("#judge-company")).to_contain_text(TEAM_COMPANY, timeout=20_000)
    expect(judge.locator("#judge-verdict")).not_to_contain_text("waiting for a mission")
    expect(judge.locator("#judge-progress")).not_to_have_text("no download yet")

    # A page opened now starts with the event log so far, from the station's journal.
    later = _page(browser, station.url + "/")
    history = later.locator("#log-list li[data-history=true]")
    expect(history.filter(has_text="GO accepted: its data will be downloaded automatically")).to_have_count(1)
    expect(history.filter(has_text=re.compile(r"automatic download done: mission \d+"))).to_have_count(1)
    expect(history.filter(has_text=re.compile(r"▶\s*GO$"))).not_to_have_count(0)
    screenshot(later, "12-history-on-a-later-page")
    for p in (page, judge, later):
        assert not p.errors, p.errors  # type: ignore[attr-defined]
        p.context.close()
