"""The Power panel (views/power_panel.js) in Chromium against the real station and float-sim: POWER_TEST
sent from the command panel's Bench form, DOC-004's table drawn when the run ends (waiting and
buoyancy-change mode, peak and mean amps, the battery voltage), matching float-sim's current model;
the status bar shows the float's current beside its voltage."""

from __future__ import annotations

import json
import re
import subprocess

import pytest
from playwright.sync_api import Page, expect

from .conftest import Station, screenshot
from .test_dashboard import wait_for_idle_float

pytestmark = pytest.mark.browser


def amps(text: str) -> float:
    m = re.fullmatch(r"(\d+\.\d{3}) A", text)
    assert m, text
    return float(m[1])


def test_power_test_from_the_dashboard_fills_doc004s_table(page: Page, station: Station) -> None:
    model = json.loads(
        subprocess.run(
            [str(station.sim), "--print-power-model"], check=True, capture_output=True, text=True, timeout=10
        ).stdout
    )
    wait_for_idle_float(page)
    panel = page.locator("#power-panel")
    expect(panel.locator("#power-summary")).to_contain_text("no POWER_TEST yet")
    expect(page.locator("#status-bar [data-field=battery]")).to_have_text(
        re.compile(r"^\d+\.\d\d V · \d+ mA$"), timeout=10_000
    )

    form = page.locator("form.command-form[data-command=POWER_TEST]")
    form.locator("input[name=wait_s]").fill("2")
    form.locator("input[name=stroke_u]").fill("0.2")
    page.locator("button[type=submit][data-command=POWER_TEST]").click()
    expect(page.locator("#command-result")).to_contain_text("POWER_TEST_RECVD", timeout=10_000)

    rows = panel.locator("#power-table tbody tr")
    expect(rows).to_have_count(4, timeout=60_000)
    assert rows.evaluate_all("(rs) => rs.map((r) => r.dataset.mode)") == [
        "waiting",
        "buoyancy_change",
        "filling",
        "emptying",
    ]
    expect(rows.nth(0).locator("th")).to_have_text("Waiting mode")
    expect(panel.locator("#power-summary")).to_contain_text("steps/s (mission speed)")
    for i, mode in ((0, "waiting"), (2, "filling"), (3, "emptying")):
        cells = rows.nth(i).locator("td")
        peak, mean = amps(cells.nth(0).inner_text()), amps(cells.nth(1).inner_text())
        want = model[mode]["current_a"]
        assert abs(mean - want) <= 0.05 * want, (mode, mean, want)
        assert abs(peak - want) <= 0.05 * want, (mode, peak, want)
        expect(cells.nth(2)).to_have_text(re.compile(r"^\d+\.\d\d V \(lowest \d+\.\d\d V\)$"))
    screenshot(panel, "power-panel")
