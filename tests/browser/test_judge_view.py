"""The judges' view (/judge): the pre-descent packet as the MATE line, each hold's packets as the
download brings them, the checklist and the verdict, in type large enough for a projector (1920x1080)
and a phone (390x844), with nothing scrolling sideways."""

from __future__ import annotations

import pytest
from playwright.sync_api import Browser, Page, expect

from .conftest import Station, screenshot
from .test_mission import fly_mission_from_the_page

pytestmark = pytest.mark.browser

# While the download runs: the largest number of hold packets seen while the verdict was provisional.
WATCH_HOLDS = """() => {
  window.judgeSeen = 0;
  new MutationObserver(() => {
    if (document.querySelector("#judge-verdict").textContent.startsWith("downloading")) {
      window.judgeSeen = Math.max(window.judgeSeen, document.querySelectorAll(".hold-packets li").length);
    }
  }).observe(document.body, { subtree: true, childList: true, characterData: true });
}"""

LAYOUT = """() => {
  const px = (sel) => parseFloat(getComputedStyle(document.querySelector(sel)).fontSize);
  const doc = document.documentElement;
  const outside = [...document.querySelectorAll("body *")].filter((e) => {
    const r = e.getBoundingClientRect();
    return r.width > 0 && (r.right > doc.clientWidth + 1 || r.left < -1);
  }).map((e) => e.id || e.className || e.tagName);
  return {
    overflow: doc.scrollWidth - doc.clientWidth,
    outside,
    predescent: px("#judge-predescent"),
    hold: px(".hold-packets li"),
    verdict: px("#judge-verdict"),
    checklist: px(".judge-checklist li"),
  };
}"""


def check_layout(judge: Page, min_hold_px: float) -> dict:
    facts = judge.evaluate(LAYOUT)
    assert facts["overflow"] <= 0 and facts["outside"] == [], facts  # nothing scrolls sideways
    assert facts["hold"] >= min_hold_px, facts
    assert facts["predescent"] >= facts["hold"] and facts["verdict"] >= facts["predescent"], facts
    return facts


def test_judges_follow_the_mission_on_a_projector_and_a_phone(
    browser: Browser, page: Page, station: Station
) -> None:
    expect(page.locator("a.judge-link")).to_have_attribute("href", "judge/")  # from the dashboard
    context = browser.new_context(viewport={"width": 1920, "height": 1080})
    judge = context.new_page()
    errors: list[str] = []
    judge.on("pageerror", lambda e: errors.append(str(e)))
    judge.goto(station.url + "/judge")
    expect(judge.locator("#judge-verdict")).to_have_text("waiting for a mission")
    judge.evaluate(WATCH_HOLDS)

    mission_id, stored = fly_mission_from_the_page(page, station)
    verdict = stored["verdict"]
    records = stored["records"]

    # The pre-descent packet in the rulebook's form, with the float's UTC time (set by the station).
    pre = stored["predescent_live"]
    line = judge.locator("#judge-predescent")
    depth = f"{pre['depth_m']:.2f}".replace("-0.00", "0.00")  # the rulebook line has no negative zero
    expect(line).to_have_text(
        f"{pre['company_number']} {pre['time']} {pre['pressure_kpa']:.1f} kPa {depth} meters"
    )
    assert pre["time"].endswith(" UTC")
    expect(judge.locator("#judge-company")).to_have_text(f"company {pre['company_number']}")

    # The holds filled in while the download ran, then show the station's evidence: 7 packets each.
    assert judge.evaluate("window.judgeSeen") > 0, "no hold packet was shown before the mission was stored"
    expect(judge.locator("#judge-verdict")).to_have_text("PASS" if verdict["pass"] else "FAIL")
    for p in verdict["profiles"]:
        for r in p["requirements"]:
            if r["id"] not in ("deep_hold", "shallow_hold"):
                continue
            hold = judge.locator(f"[data-profile='{p['profile_id']}'] [data-hold={r['id']}]")
            lines = hold.locator(".hold-packets li")
            expect(lines).to_have_count(len(r["evidence"]))
            first = records[r["evidence"][0]["seq"]]["packet"]
            expect(lines.first).to_contain_text(
                f"{first['pressure_kpa']:.1f} kPa {first['depth_m']:.2f} meters"
            )
            expect(lines.first).to_contain_text(" UTC ")
            expect(hold.locator("h3")).to_contain_text(f"{len(r['evidence'])} / 7")
    expected_items = len(verdict["requirements"]) + sum(len(p["requirements"]) for p in verdict["profiles"])
    expect(judge.locator("#judge-checklist li")).to_have_count(expected_items)

    projector = check_layout(judge, min_hold_px=20)
    # On the projector the whole view fits the screen: nobody scrolls while the judges read.
    assert judge.evaluate("document.documentElement.scrollHeight") <= 1080
    screenshot(judge, "40-judge-1920x1080")

    judge.set_viewport_size({"width": 390, "height": 844})
    phone = check_layout(judge, min_hold_px=16)
    assert phone["hold"] < projector["hold"]  # the type follows the screen
    for sel in (
        "#judge-verdict",
        "#judge-predescent",
        "#judge-checklist li >> nth=0",
        ".hold-packets li >> nth=0",
    ):
        judge.locator(sel).scroll_into_view_if_needed()
        expect(judge.locator(sel)).to_be_visible()
    screenshot(judge, "41-judge-390x844")

    # A judge opening the page later sees the stored mission the same way.
    late = context.new_page()
    late.goto(station.url + "/judge/")
    expect(late.locator("#judge-verdict")).to_have_text("PASS" if verdict["pass"] else "FAIL")
    expect(late.locator(".hold-packets li")).to_have_count(judge.locator(".hold-packets li").count())
    context.close()
    assert not errors, errors
    assert mission_id
