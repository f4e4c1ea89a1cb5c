"""Issue 24's done-when: the embedded float-sim's float fitted after a fit-plan mission entirely from the
dashboard, with no file picked by hand: Run fitting test plan (PROFILE_SET, GO, download and the whole
flash log over the radio, its progress shown), then Fit float-sim on that mission, whose report names
the geometry it used (the mission's float profile) and what that geometry moves."""

from __future__ import annotations

import re

import pytest
from playwright.sync_api import Page, expect

from .conftest import Station, screenshot
from .test_fit_panel import wait_connected

pytestmark = pytest.mark.browser


def test_fit_the_float_from_the_dashboard_after_the_fitting_plan(page: Page, station: Station) -> None:
    wait_connected(station)
    panel = page.locator("#fit-panel")
    asked: list[str] = []

    def accept(dialog: object) -> None:
        asked.append(dialog.message)  # type: ignore[attr-defined]
        dialog.accept()  # type: ignore[attr-defined]

    page.on("dialog", accept)
    page.locator("#fit-plan").click()
    out = panel.locator("#fit-output")
    # The fetch's progress is on the panel while it runs: rows of the float's announced total.
    expect(out).to_contain_text(
        re.compile(r"Fetching the flash log over the radio: \d+ / \d+ rows"), timeout=300_000
    )
    expect(out).to_contain_text("stored with its flash log", timeout=300_000)
    assert asked and "fitting test plan" in asked[0]
    text = out.inner_text()
    mission = re.search(r"Mission (\d+) stored", text)
    assert mission, text
    assert f"float-station fit {mission.group(1)}" in text  # the next step is the radio path
    held = station.api("GET", f"/missions/{mission.group(1)}/flash-log").json()
    assert held["complete"] and held["rows"] == held["total_records"]
    expect(page.locator("#mission-select")).to_have_value(mission.group(1))

    page.locator("#fit-run").click()
    table = panel.locator("table.fit-table")
    expect(table).to_be_visible(timeout=180_000)
    expect(table).to_contain_text("kb_mps2")
    expect(out).to_contain_text(f"Fit of mission_{mission.group(1)}")
    # The twin flew the mission with the float's own settings: its prediction is drawn and measured.
    expect(panel.locator("p.fit-twin")).to_contain_text(
        re.compile(r"Twin flying the mission's settings .*: RMS \d+\.\d cm")
    )
    used = panel.locator("ul.fit-geometry-used")
    expect(used).to_contain_text("diameter_m 0.1 m from the mission's float profile; moves dry_mass_kg")
    expect(used).to_contain_text("syringe_ml 60 mL from the mission's float profile; only the fit's start")
    page.wait_for_function("document.querySelector('img.fit-plot').naturalWidth > 0")
    screenshot(panel, "fit-over-radio")
