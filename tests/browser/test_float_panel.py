"""The Float panel (views/float_panel.js) in Chromium against the real station and float-sim: the
float's profile beside the team's file with the differences highlighted, the file applied in one
confirmed dialog, exported as a file, a venue preset; GO refused while the float's profile differs
and flown with the dialog's force_profile box; the judges' view shows the sensor offset and bands."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from playwright.sync_api import Browser, Page, expect

from float_station.profiles import document

from .conftest import Station, screenshot
from .test_dashboard import confirm_and_send, wait_for_idle_float

pytestmark = pytest.mark.browser


def team_file() -> str:
    p = document.defaults()
    p.values.update({"company": "EX42", "syringe_ml": 57.4, "hull_diameter_m": 0.12})
    return document.dumps(document.Profile(document.check_values(p.values)))


def test_the_team_file_beside_the_float_applied_exported_and_go_checked(
    browser: Browser, page: Page, station: Station, tmp_path: Path
) -> None:
    wait_for_idle_float(page)
    panel = page.locator("#float-panel")
    panel.locator("#float-read").click()
    expect(panel.locator("#float-hash")).to_have_text(
        re.compile(r"^[0-9a-f]{8} \(stored|defaults"), timeout=15_000
    )
    expect(panel.locator("#float-table tbody tr")).to_have_count(53)

    path = tmp_path / "team.json"
    path.write_text(team_file())
    panel.locator("#float-file").set_input_files(str(path))
    expect(panel.locator("#float-diff-count")).to_have_text("3 field(s) differ")
    differing = panel.locator("#float-table tr.differs")
    expect(differing).to_have_count(3)
    assert sorted(differing.evaluate_all("rows => rows.map(r => r.dataset.field)")) == [
        "company",
        "hull_diameter_m",
        "syringe_ml",
    ]
    screenshot(panel, "float-panel-differences")

    # Apply: one dialog naming the commands; cancel sends nothing, confirm applies and verifies.
    panel.locator("#float-apply").click()
    dialog = page.locator("#float-confirm")
    expect(dialog).to_be_visible()
    expect(dialog.locator("#float-confirm-text")).to_contain_text("COMPANY_SET EX42")
    page.locator("#float-confirm-cancel").click()
    expect(panel.locator("#float-status")).to_have_text("apply cancelled: nothing sent")
    panel.locator("#float-apply").click()
    page.locator("#float-confirm-ok").click()
    expect(panel.locator("#float-status")).to_contain_text("applied and verified", timeout=30_000)
    expect(panel.locator("#float-table tr.differs")).to_have_count(0)
    assert station.api("GET", "/float").json()["matches"] is True

    # Export: the float's own profile, bit for bit the team's file.
    with page.expect_download() as dl:
        panel.locator("#float-export").click()
    assert Path(dl.value.path()).read_text() == path.read_text()

    # A venue preset changes the file side only (nothing sent): the water row now differs.
    panel.locator("#float-venue").select_option("world")
    panel.locator("#float-venue-set").click()
    expect(panel.locator("#float-status")).to_contain_text("SG 1.025")
    expect(panel.locator("#float-table tr.differs")).to_have_count(1)
    expect(panel.locator("#float-table tr[data-field=water_kg_m3] td").nth(2)).to_have_text("1025")

    # Someone changes the float by hand: GO is refused naming the field, the dialog then offers the box.
    r = station.api("POST", "/commands/COMPANY_SET", json={"params": {"company": "EX77"}})
    assert r.status_code == 200, r.text
    wait_for_idle_float(page)
    confirm_and_send(page, "GO")
    result = page.locator("#command-result")
    expect(result).to_contain_text("GO refused", timeout=10_000)
    expect(result).to_contain_text("company EX77 on the float, EX42 expected")
    page.locator("button[type=submit][data-command=GO]").first.click()
    expect(page.locator("#confirm-warning")).to_contain_text("company EX77 on the float, EX42 expected")
    force = page.locator("#confirm-force-profile")
    expect(force).to_be_visible()
    screenshot(page.locator("#confirm-dialog"), "go-profile-mismatch")
    force.check()
    page.locator("#confirm-ok").click()
    expect(result).to_contain_text("GO_RECVD", timeout=10_000)

    # The judges see the profile with the sensor offset and the adjusted bands.
    judge = browser.new_context(viewport={"width": 1280, "height": 900}).new_page()
    judge.goto(station.url + "/judge")
    lines = judge.locator("#judge-float-profile")
    expect(lines).to_contain_text("Bar02 port 0.02 m below the top, 0.58 m above the bottom", timeout=15_000)
    expect(lines).to_contain_text("as written 2.27–2.83 m = sensor 1.69–2.25 m")
    expect(lines).to_contain_text("shallow band for the sensor 0.09–0.75 m (top 0.07–0.73 m)")
    judge.context.close()
    assert json.loads(path.read_text())["fields"]["company"] == "EX42"
