"""The command panel: built from the station's table, validated inputs, one command at a time, STOP
always available, CLEAR_SD confirmed, usable from the keyboard."""

from __future__ import annotations

import time
from collections.abc import Callable

import pytest
from playwright.sync_api import Browser, Locator, Page, expect

from .conftest import SIM_SPEED, Station, screenshot
from .test_dashboard import confirm_and_send, name_the_team, wait_for_idle_float
from .test_mission import MISSION_MS

pytestmark = [pytest.mark.browser, pytest.mark.long_pole(40)]


def form(page: Page, name: str) -> Locator:
    return page.locator(f"form.command-form[data-command={name}]")


def button(page: Page, name: str) -> Locator:
    """The button that sends command NAME."""
    return page.locator(f"button[type=submit][data-command={name}]")


def test_panel_has_every_command_of_the_station_with_its_ranges(page: Page, station: Station) -> None:
    table = station.api("GET", "/commands").json()
    expect(page.locator("form.command-form")).to_have_count(len(table))
    for command in table:
        f = form(page, command["name"])
        expect(button(page, command["name"])).to_have_text(command["name"])
        for param in command["params"]:
            if param["choices"]:  # the valid names are known: a select of exactly those
                options = f.locator(f"select[name={param['name']}] option")
                assert options.evaluate_all("(os) => os.map((o) => o.value)") == param["choices"]
                continue
            field = f.locator(f"input[name={param['name']}]")
            # Text parameters (COMPANY_SET) are bounded in length, numbers in value.
            low, high = ("minlength", "maxlength") if param["kind"] == "text" else ("min", "max")
            assert float(field.get_attribute(low)) == param["min"], (command["name"], param)
            assert float(field.get_attribute(high)) == param["max"], (command["name"], param)


def test_out_of_range_parameter_is_refused_before_sending(page: Page, station: Station) -> None:
    wait_for_idle_float(page)
    syringe = form(page, "SYRINGE_SET")
    syringe.locator("input[name=u]").fill("1.5")
    syringe.locator("input[name=dur_s]").fill("2")
    button(page, "SYRINGE_SET").click()
    expect(syringe.locator(".param-error")).to_have_text("u must be within 0 to 1")
    expect(syringe.locator("input[name=u]")).to_have_attribute("aria-invalid", "true")
    # Nothing went to ESPB.
    expect(page.locator("#log-list li.log-tx", has_text="SYRINGE_SET")).to_have_count(0)
    syringe.locator("input[name=dur_s]").fill("")
    syringe.locator("input[name=u]").fill("0.5")
    button(page, "SYRINGE_SET").click()
    expect(syringe.locator(".param-error")).to_contain_text("dur_s is required")


def test_parameter_command_from_the_keyboard(page: Page, station: Station) -> None:
    wait_for_idle_float(page)
    offset = form(page, "SURFACE_OFFSET").locator("input[name=m]")
    offset.focus()
    page.keyboard.type("0.12")
    page.keyboard.press("Enter")
    expect(page.locator("#command-result")).to_contain_text("SURFACE_OFF_RECVD")
    expect(page.locator("#log-list li.log-tx", has_text="SURFACE_OFFSET")).to_have_count(1)


def test_clear_sd_asks_for_confirmation(page: Page, station: Station) -> None:
    wait_for_idle_float(page)
    button(page, "CLEAR_SD").click()
    dialog = page.locator("#confirm-dialog")
    expect(dialog).to_be_visible()
    screenshot(page, "03-clear-sd-confirm")
    page.locator("#confirm-cancel").click()
    expect(page.locator("#command-result")).to_have_text("CLEAR_SD cancelled")
    expect(page.locator("#log-list li.log-tx", has_text="CLEAR_SD")).to_have_count(0)

    button(page, "CLEAR_SD").click()
    page.locator("#confirm-ok").click()
    expect(page.locator("#command-result")).to_contain_text("CMD4_RECVD")


def test_second_command_refused_while_one_is_in_flight(
    browser: Browser, start_station: Callable[..., Station]
) -> None:
    # Slower than the other tests, so the mission lasts long enough to look at it from two pages.
    station = start_station(speed=SIM_SPEED / 2)
    context = browser.new_context(viewport={"width": 1366, "height": 900})
    page = context.new_page()
    page.goto(station.url + "/")
    wait_for_idle_float(page)
    name_the_team(page)  # the station refuses GO with the placeholder EX01
    confirm_and_send(page, "GO")
    expect(page.locator("#command-result")).to_contain_text("GO_RECVD")
    expect(page.locator("#status-bar [data-field=command]")).to_contain_text("GO (executing)")

    # Every command but STOP is locked, in this page and in a teammate's page opened now.
    teammate = context.new_page()
    teammate.goto(station.url + "/")
    for p in (page, teammate):
        expect(p.locator("#command-panel")).to_have_attribute("data-in-flight", "GO")
        for name in ("GO", "LISTENING", "HOME_MOTOR", "PID_STEP", "CLEAR_SD"):
            expect(button(p, name)).to_be_disabled()
        expect(form(p, "PID_STEP").locator("input[name=depth_m]")).to_be_disabled()
        expect(button(p, "STOP")).to_be_enabled()
    screenshot(page, "04-command-in-flight")
    # The station agrees: a second command now is refused with the one in flight named.
    refused = station.api("POST", "/commands/LISTENING")
    assert refused.status_code == 409, refused.text
    assert "GO" in refused.json()["detail"]

    # When the mission is over both pages unlock.
    for p in (page, teammate):
        expect(p.locator("#command-panel")).to_have_attribute("data-in-flight", "", timeout=MISSION_MS)
        expect(button(p, "LISTENING")).to_be_enabled()
    teammate.close()

    # STOP at the surface is a latched emergency stop: the float then refuses GO, and the page says
    # why, until HOME_MOTOR re-homes it. First the float's data comes home by itself (the automatic
    # download, on by default): this STOP is for a float idle at the surface, not one replaying.
    expect(page.locator("#status-bar [data-field=link]")).to_have_text("CONN_OK", timeout=20_000)
    deadline = time.monotonic() + MISSION_MS / 1000
    while station.api("GET", "/status").json()["auto_download"]["state"] != "done":
        assert time.monotonic() < deadline, "the automatic download never ended"
        time.sleep(0.2)
    expect(page.locator("#command-panel")).to_have_attribute("data-in-flight", "", timeout=10_000)
    button(page, "STOP").click()
    result = page.locator("#command-result")
    expect(result).to_contain_text("STOP_RECVD")
    expect(page.locator("#command-panel")).to_have_attribute("data-in-flight", "", timeout=10_000)
    name_the_team(page)  # the station refuses GO with the placeholder EX01
    confirm_and_send(page, "GO")
    expect(result).to_contain_text("ERR refused")
    expect(result).to_have_attribute("data-tone", "bad")
    screenshot(page, "04b-refused-by-float")
    context.close()
