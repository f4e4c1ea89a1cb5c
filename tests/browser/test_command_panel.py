"""The command panel for people: commands in the table's sections, known names as selects, fields
pre-filled with the float's values (PROFILE_GET, CASCADE_GET) or the last accepted ones, and a
confirmation dialog before GO, BALANCE, CLEAR_SD and TRY_UPLOAD."""

from __future__ import annotations

import json
import re
import time

import pytest
from playwright.sync_api import Page, expect

from .conftest import Station, screenshot
from .test_dashboard import wait_for_idle_float

pytestmark = pytest.mark.browser


def form(page: Page, name: str):  # noqa: ANN201 - a Locator
    return page.locator(f"form.command-form[data-command={name}]")


def send(page: Page, name: str) -> None:
    page.locator(f"button[type=submit][data-command={name}]").click()


def reported(station: Station, packet_type: str) -> list[dict]:
    """The JSON packets of a type the float sent, from the station's journal."""
    lines = station.api("GET", "/journal", params={"limit": 5000}).json()
    out = []
    for line in lines:
        if line["direction"] == "rx" and line["text"].startswith("{"):
            packet = json.loads(line["text"])
            if packet.get("type") == packet_type:
                out.append(packet)
    return out


def test_commands_are_in_the_sections_of_the_table(page: Page, station: Station) -> None:
    table = station.api("GET", "/commands").json()
    sections = page.locator("#command-list section.command-group")
    expect(sections).to_have_count(4)
    assert sections.evaluate_all("(ss) => ss.map((s) => s.dataset.group)") == [
        "Mission",
        "Tuning",
        "Bench",
        "Maintenance",
    ]
    for command in table:
        if command["name"] in ("GO", "LISTENING", "STOP"):  # always in view at the top
            expect(page.locator(f"#primary-commands form[data-command={command['name']}]")).to_have_count(1)
            continue
        section = page.locator(f"section.command-group[data-group={command['group']}]")
        expect(section.locator(f"form[data-command={command['name']}]")).to_have_count(1)
    # The ones that ask first are marked, so they do not look like everyday commands.
    for name in ("BALANCE", "CLEAR_SD", "TRY_UPLOAD"):
        expect(page.locator(f"button[data-command={name}]")).to_have_class(re.compile("caution"))
    expect(page.locator("button[data-command=HOME_MOTOR]")).not_to_have_class(re.compile("caution"))
    screenshot(page.locator("#more-commands"), "30-grouped-command-panel")


def test_controller_set_offers_exactly_the_tables_names(page: Page, station: Station) -> None:
    wait_for_idle_float(page)
    select = form(page, "CONTROLLER_SET").locator("select[name=name]")
    assert select.evaluate("(s) => [...s.options].map((o) => o.value)") == ["cascade", "pid"]
    select.select_option("pid")
    send(page, "CONTROLLER_SET")
    expect(page.locator("#command-result")).to_contain_text("CONTROLLER_SET_RECVD")
    sent = [
        j["text"]
        for j in station.api("GET", "/journal", params={"limit": 5000}).json()
        if j["direction"] == "tx"
    ]
    assert "CONTROLLER_SET pid" in sent


def test_profile_get_fills_the_mission_fields_with_the_floats_values(page: Page, station: Station) -> None:
    wait_for_idle_float(page)
    profile = form(page, "PROFILE_SET")
    expect(profile.locator("input[name=deep_bottom_m]")).to_have_value("")  # nothing reported yet
    send(page, "PROFILE_GET")
    expect(page.locator("#command-result")).to_contain_text("PROFILE_GET_RECVD")
    expect(profile.locator("input[name=count]")).not_to_have_value("")
    packet = reported(station, "profile")[-1]
    for name in ("count", "deep_bottom_m", "shallow_top_m", "tolerance_m", "hold_s", "descent_timeout_s"):
        field = profile.locator(f"input[name={name}]")
        assert float(field.input_value()) == pytest.approx(packet[name]), name
        expect(field).to_have_attribute("data-source", "float")
    assert float(form(page, "SURFACE_OFFSET").locator("input[name=m]").input_value()) == pytest.approx(
        packet["surface_offset_m"]
    )
    expect(form(page, "COMPANY_SET").locator("input[name=company]")).to_have_value(packet["company_number"])
    expect(profile.locator(".param-range[data-source=float]").first).to_be_visible()
    screenshot(profile, "31-profile-prefilled")
    # A field someone is editing is not overwritten by the next report.
    profile.locator("input[name=hold_s]").fill("42")
    page.locator("body").click()
    send(page, "PROFILE_GET")
    expect(page.locator("#command-result")).to_contain_text("PROFILE_GET_RECVD")
    page.wait_for_timeout(500)
    expect(profile.locator("input[name=hold_s]")).to_have_value("42")


def test_cascade_get_turns_the_parameter_name_into_a_select_with_ranges(page: Page, station: Station) -> None:
    wait_for_idle_float(page)
    cascade = form(page, "CASCADE_SET")
    expect(cascade.locator("input[name=name]")).to_have_count(1)  # free text until the float lists them
    send(page, "CASCADE_GET")
    expect(page.locator("#command-result")).to_contain_text("CASCADE_GET_RECVD")
    select = form(page, "CASCADE_SET").locator("select[name=name]")
    expect(select).to_have_count(1, timeout=10_000)
    # CASCADE_GET's reply spans several packets and the journal is written in batches: poll until the
    # journal holds every packet whose parameters the select offers.
    params: dict[str, list[float]] = {}
    options: list[str] = []
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        params = {}
        for packet in reported(station, "cascade_params"):
            params.update(packet["params"])
        options = select.evaluate("(s) => [...s.options].map((o) => o.value)")
        if params and options == list(params):
            break
        page.wait_for_timeout(250)
    assert options == list(params)
    name = list(params)[1]
    value, low, high = params[name]
    select.select_option(name)
    cascade = form(page, "CASCADE_SET")
    value_field = cascade.locator("input[name=value]")
    assert float(value_field.input_value()) == pytest.approx(value, rel=1e-5)
    expect(cascade.locator(".param-range").nth(1)).to_contain_text(f"{low:g}")
    screenshot(cascade, "32-cascade-select")
    # The value is checked against that parameter's own range before anything is sent.
    value_field.fill(str(high * 2 + 1))
    send(page, "CASCADE_SET")
    expect(cascade.locator(".param-error")).to_contain_text("value must be within")
    tx = [
        j["text"]
        for j in station.api("GET", "/journal", params={"limit": 5000}).json()
        if j["direction"] == "tx"
    ]
    assert not any(t.startswith("CASCADE_SET") for t in tx)


def test_values_last_accepted_are_offered_again_after_a_reload(page: Page, station: Station) -> None:
    wait_for_idle_float(page)
    gains = form(page, "PARAMS")
    for name, value in (("kp", "0.25"), ("ki", "0.01"), ("kd", "0.5")):
        gains.locator(f"input[name={name}]").fill(value)
    send(page, "PARAMS")
    expect(page.locator("#command-result")).to_contain_text("CHNG_PARMS_RECVD")
    page.reload()
    gains = form(page, "PARAMS")
    expect(gains.locator("input[name=kp]")).to_have_value("0.25", timeout=10_000)
    expect(gains.locator("input[name=kd]")).to_have_value("0.5")
    expect(gains.locator("input[name=kp]")).to_have_attribute("data-source", "last sent")


@pytest.mark.parametrize("name", ["BALANCE", "TRY_UPLOAD", "GO"])
def test_risky_commands_ask_first_and_cancel_sends_nothing(page: Page, station: Station, name: str) -> None:
    wait_for_idle_float(page)
    table = {c["name"]: c for c in station.api("GET", "/commands").json()}
    send(page, name)
    dialog = page.locator("#confirm-dialog")
    expect(dialog).to_be_visible()
    expect(page.locator("#confirm-text")).to_contain_text(table[name]["confirm"])
    expect(page.locator("#confirm-ok")).to_have_text(f"Send {name}")
    if name == "GO":
        expect(page.locator("#confirm-warning")).to_be_hidden()  # a fresh float holds no unsent data
    screenshot(page, f"33-confirm-{name.lower()}")
    page.locator("#confirm-cancel").click()
    expect(dialog).to_be_hidden()
    expect(page.locator("#command-result")).to_have_text(f"{name} cancelled")
    tx = [
        j["text"]
        for j in station.api("GET", "/journal", params={"limit": 5000}).json()
        if j["direction"] == "tx"
    ]
    assert name not in tx
    # Escape is a cancel too.
    send(page, name)
    expect(dialog).to_be_visible()
    page.keyboard.press("Escape")
    expect(page.locator("#command-result")).to_have_text(f"{name} cancelled")
