"""A whole MATE mission from the page against the simulated float: GO, idle with data, LISTENING, the
judges' plot of both profiles with the station's checklist, the CSV and the PNG; and the simulated
float's mission passing that checklist."""

from __future__ import annotations

import csv
import io
import re

import pytest
from playwright.sync_api import Page, expect

from float_station import contract_gen

from .conftest import SIM_SPEED, Station, screenshot
from .test_dashboard import confirm_and_send, name_the_team, wait_for_idle_float

pytestmark = pytest.mark.browser

SPEC_COLUMNS = list(contract_gen.SPEC_COLUMNS)  # the spec's seven, in order
# Two profiles with their holds take 4-10 minutes of float time (phase timeouts); allow a slow machine.
# A 10-min mission at SIM_SPEED, with room for a loaded machine (float-sim drops what it cannot keep up).
MISSION_MS = int(600_000 / SIM_SPEED) + 120_000


def chart_summary(page: Page, selector: str) -> dict:
    """What the Chart.js instance on a canvas draws: dataset labels and point counts, annotation ids."""
    return page.evaluate(
        """(sel) => {
            const chart = Chart.getChart(document.querySelector(sel));
            return {
              datasets: chart.data.datasets.map((d) => ({label: d.label, points: d.data.length})),
              annotations: Object.keys(chart.options.plugins.annotation.annotations),
              yReversed: chart.options.scales.y.reverse === true,
            };
        }""",
        selector,
    )


def fly_mission_from_the_page(page: Page, station: Station) -> tuple[str, dict]:
    """GO, wait for the float to come back idle with data, LISTENING, until the mission view shows the
    stored mission; returns its id and the station's body for it."""
    wait_for_idle_float(page)
    # This flight downloads by hand (LISTENING); the automatic download is test_guided_run's.
    switch = page.locator("#auto-download-switch")
    expect(switch).to_be_checked(timeout=10_000)
    switch.uncheck()
    expect(page.locator("#auto-download-text")).to_have_attribute("data-state", "off")
    name_the_team(page)  # the station refuses GO with the placeholder EX01
    confirm_and_send(page, "GO")
    expect(page.locator("#command-result")).to_contain_text("GO_RECVD")

    # The pre-descent packet is shown large for the judges before the float dives.
    pre = page.locator("[data-testid=pre-descent]")
    expect(pre).to_be_visible(timeout=10_000)
    expect(pre).to_contain_text(re.compile(r"EX\d\d"))
    expect(pre).to_contain_text("kPa")
    screenshot(page, "05-pre-descent")

    # The mission ends with GO done, the float back in radio contact, idle and holding data.
    panel = page.locator("#command-panel")
    expect(panel).to_have_attribute("data-in-flight", "GO")
    screenshot(page, "05b-mission-running")
    expect(panel).to_have_attribute("data-in-flight", "", timeout=MISSION_MS)
    expect(page.locator("#status-bar [data-field=state]")).to_have_text("CONNECTED_W_DATA", timeout=10_000)
    # ESPB's link probe notices the float surfacing within a STATUS poll or two.
    expect(page.locator("#status-bar [data-field=link]")).to_have_text("CONN_OK", timeout=20_000)
    screenshot(page, "06-idle-with-data")

    # GO now would add a mission to a log not yet downloaded: its confirmation says so.
    page.locator("#primary-commands button[data-command=GO]").click()
    warning = page.locator("#confirm-warning")
    expect(warning).to_be_visible()
    expect(warning).to_contain_text("not downloaded")
    expect(warning).to_contain_text("CONNECTED_W_DATA")
    screenshot(page, "06b-go-with-unsent-data")
    page.locator("#confirm-cancel").click()
    expect(page.locator("#command-result")).to_have_text("GO cancelled")

    page.locator("#primary-commands button[data-command=LISTENING]").click()
    expect(page.locator("#download")).to_be_visible(timeout=10_000)
    # While it runs: n / N records, kB of kB and an ETA (from the float's DATA_TOTAL).
    expect(page.locator("#download-count")).to_contain_text(re.compile(r"\d+ / \d+ records"), timeout=10_000)
    screenshot(page, "07-downloading")

    mission_view = page.locator("#mission-view")
    expect(mission_view).to_have_attribute("data-mission-id", re.compile(r"^\d+$"), timeout=120_000)
    mission_id = mission_view.get_attribute("data-mission-id")
    assert mission_id is not None
    stored = station.api("GET", f"/missions/{mission_id}").json()
    # The float announced the replay's total: the page counted up to it, with the bytes.
    n = len(stored["records"])
    expect(page.locator("#download-count")).to_contain_text(f"{n} / {n} records", timeout=10_000)
    expect(page.locator("#download-count")).to_contain_text(" kB / ")
    progress = page.locator("#download-progress")
    assert progress.evaluate("(p) => p.value === p.max && p.max > 1")
    return mission_id, stored


def test_whole_mission_from_the_page(page: Page, station: Station) -> None:
    mission_id, stored = fly_mission_from_the_page(page, station)
    mission_view = page.locator("#mission-view")
    expect(mission_view).to_have_attribute("data-profiles", "2")
    verdict = stored["verdict"]

    # Both profiles plotted depth-down, with the bands, the surface line and the profile boundaries.
    plot = chart_summary(page, "#mission-chart")
    assert plot["yReversed"]
    labels = [d["label"] for d in plot["datasets"] if d["points"] > 0]
    assert any(label.startswith("profile 1") for label in labels), labels
    assert any(label.startswith("profile 2") for label in labels), labels
    for key in ("surface", "deepBand", "shallowBand", "profile1", "profile2"):
        assert key in plot["annotations"], plot["annotations"]

    # The checklist beside the plot is the station's verdict, item by item.
    checks = page.locator("#checklist-items li")
    expected = len(verdict["requirements"]) + sum(len(p["requirements"]) for p in verdict["profiles"])
    expect(checks).to_have_count(expected)
    failed = sum(1 for r in verdict["requirements"] if not r["pass"]) + sum(
        1 for p in verdict["profiles"] for r in p["requirements"] if not r["pass"]
    )
    expect(page.locator("#checklist-items li[data-pass=false]")).to_have_count(failed)

    # The packets table holds every stored record.
    expect(page.locator("#packet-count")).to_have_text(str(len(stored["records"])))
    page.locator("details.packets summary").click()
    expect(page.locator("#packets-table tbody tr")).to_have_count(len(stored["records"]))
    screenshot(page, "08-mission-view")
    screenshot(mission_view, "mission-view")

    # The CSV downloaded from the page is the station's export: the spec's columns, one row per record.
    with page.expect_download() as download_info:
        page.locator("#csv-download").click()
    body = download_info.value.path().read_bytes()
    assert body == station.api("GET", f"/missions/{mission_id}.csv").content
    rows = list(csv.reader(io.StringIO(body.decode())))
    assert rows[0][: len(SPEC_COLUMNS)] == SPEC_COLUMNS
    assert len(rows) - 1 == len(stored["records"])
    assert len(rows) - 1 >= 20

    with page.expect_download() as png_info:
        page.locator("#png-save").click()
    assert png_info.value.path().read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png_info.value.suggested_filename == f"mission-{mission_id}.png"

    # The stored mission is listed and selected, and still there after a station restart.
    expect(page.locator("#mission-select option:checked")).to_contain_text(f"#{mission_id}")
    station.stop()
    station.start()
    page.reload()
    expect(page.locator("#mission-select option:checked")).to_contain_text(f"#{mission_id}")
    expect(mission_view).to_have_attribute("data-profiles", "2")
    expect(checks).to_have_count(expected)


def test_simulated_mission_passes_the_mate_checklist(page: Page, station: Station) -> None:
    _, stored = fly_mission_from_the_page(page, station)
    verdict = stored["verdict"]
    # The simulated float passes every MATE requirement, the page says PASS beside the plot and
    # highlights the four 7-packet hold windows (2 profiles x deep and shallow).
    assert verdict["pass"] is True, [
        (p.get("profile_id"), r["id"], r["detail"])
        for p in [{"requirements": verdict["requirements"]}, *verdict["profiles"]]
        for r in p["requirements"]
        if not r["pass"]
    ]
    expect(page.locator("#verdict")).to_have_text("PASS")
    expect(page.locator("#checklist-items li[data-pass=false]")).to_have_count(0)
    holds = [a for a in chart_summary(page, "#mission-chart")["annotations"] if a.startswith("hold")]
    assert len(holds) == 4, holds
    page.locator("details.packets summary").click()
    expect(page.locator("#packets-table tbody tr.in-hold")).to_have_count(4 * 7)
    screenshot(page.locator("#mission-view"), "mission-view-pass")
