"""The fit in the dashboard (views/fit_panel.js) in Chromium against the real station and float-sim:
a DUMP_LOG CSV of the fitting test plan picked beside the stored missions, the job's progress, the
report and plot, and the confirmed apply of the proposed controller settings."""

from __future__ import annotations

import time
from pathlib import Path

import pytest
from playwright.sync_api import Page, expect

from float_station.contract_gen import SPEC_COLUMNS
from float_station.fit import plan, simrun

from .conftest import Station, screenshot

pytestmark = pytest.mark.browser


def wait_connected(station: Station, timeout: float = 60.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        bridge = station.api("GET", "/status").json().get("bridge") or {}
        if bridge.get("state") in ("CONNECTED", "CONNECTED_W_DATA"):
            return
        time.sleep(0.2)
    raise AssertionError("float never connected")


def test_fit_a_dump_log_and_apply(page: Page, station: Station, tmp_path: Path) -> None:
    dump = tmp_path / "pool-test.csv"
    dump.write_text(
        simrun.run({"run": {"go_at_s": 5}}, [*plan.PLAN_CASCADE, plan.PLAN_PROFILE], seed=5).flash_csv
    )
    panel = page.locator("#fit-panel")
    expect(panel.locator("#fit-scenario")).to_have_text("float-sim runs: default float")
    page.locator("#fit-run").click()  # no mission stored yet
    expect(panel.locator(".fit-error")).to_have_text("Pick a stored mission first.")

    page.locator("#fit-file").set_input_files(str(dump))
    table = panel.locator("table.fit-table")
    expect(table).to_be_visible(timeout=60_000)
    expect(table.locator("tr").first).to_contain_text("neutral_u_1_5m")
    expect(table).to_contain_text("kb_mps2")
    expect(panel.locator("#fit-output")).to_contain_text("residual RMS")
    plot = panel.locator("img.fit-plot")
    expect(plot).to_be_visible()
    page.wait_for_function("document.querySelector('img.fit-plot').naturalWidth > 0")
    screenshot(panel, "fit-report")

    wait_connected(station)
    asked: list[str] = []

    def accept(dialog: object) -> None:
        asked.append(dialog.message)  # type: ignore[attr-defined]
        dialog.accept()  # type: ignore[attr-defined]

    page.on("dialog", accept)
    page.locator("#fit-apply").click()
    expect(page.locator("#fit-apply")).to_contain_text("Applied:", timeout=30_000)
    assert asked and "CASCADE_SET kb_mps2" in asked[0]
    expect(page.locator("#fit-apply")).to_contain_text("kb_mps2 CASCADE_SET_RECVD")
    # CASCADE_SET persists: the note says the float stored them and the station now expects that profile.
    expect(page.locator("#fit-apply-note")).to_contain_text("written to the float's stored profile")
    assert station.api("GET", "/float").json()["matches"] is True


def test_a_refused_log_says_what_the_fit_needs(page: Page, tmp_path: Path) -> None:
    thin = tmp_path / "thin.csv"
    header = ",".join(SPEC_COLUMNS) + ",depth_top_m,syringe_u"
    rows = ["EX01,1,0,110,1.6,descending,1.1,1.0,0.5", "EX01,1,1,111,1.7,descending,1.2,1.1,0.6"]
    thin.write_text("\n".join([header, *rows]) + "\n")
    page.locator("#fit-file").set_input_files(str(thin))
    expect(page.locator("#fit-panel .fit-error")).to_contain_text("the fit needs a continuous trace")
