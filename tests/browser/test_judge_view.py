"""The judges' view (/judge): the pre-descent packet as the MATE line in UTC, the dashboard's
depth-vs-time graph with the seven packets of each hold marked, each hold's packets as the download
brings them, the checklist and the verdict, in type large enough for a projector (1920x1080) and a
phone (390x844), with nothing scrolling sideways there, on the dashboard or on the replay page."""

from __future__ import annotations

import re
from decimal import ROUND_HALF_UP, Decimal

import pytest
from playwright.sync_api import Browser, Page, expect

from .conftest import Station, screenshot
from .test_dashboard import wait_for_idle_float
from .test_mission import chart_summary, fly_mission_from_the_page


def js_fixed(x: float, digits: int) -> str:
    """What the page's toFixed writes: the exact binary value, a tie rounded away from zero. Python's
    format rounds a tie to even (118.25 -> 118.2, the page 118.3: CI met one such pressure)."""
    return str(Decimal(x).quantize(Decimal(1).scaleb(-digits), rounding=ROUND_HALF_UP))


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

# Every text the verdict line and the download line showed while the mission ran.
WATCH_TEXTS = """() => {
  window.judgeTexts = new Set();
  const keep = () => {
    window.judgeTexts.add(document.querySelector("#judge-verdict").textContent);
    window.judgeTexts.add(document.querySelector("#judge-progress").textContent);
  };
  new MutationObserver(keep).observe(document.body, { subtree: true, childList: true, characterData: true });
}"""

# The marked packets as Chart.js draws them on the judges' graph: one dataset per hold.
MARKERS = """() => Chart.getChart(document.querySelector("#judge-chart")).data.datasets
  .filter((d) => d.packetMarkers)
  .map((d) => ({ profile: d.packetMarkers.profile, kind: d.packetMarkers.kind, points: d.data }))"""

SIDEWAYS = "() => document.documentElement.scrollWidth - document.documentElement.clientWidth"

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
    # The team's own company number (the float profile's), not the default EX01.
    wait_for_idle_float(page)
    r = station.api("POST", "/commands/COMPANY_SET", json={"params": {"company": "EX42"}})
    assert r.status_code == 200, r.text
    context = browser.new_context(viewport={"width": 1920, "height": 1080})
    judge = context.new_page()
    errors: list[str] = []
    judge.on("pageerror", lambda e: errors.append(str(e)))
    judge.goto(station.url + "/judge")
    expect(judge.locator("#judge-verdict")).to_have_text("waiting for a mission")
    judge.evaluate(WATCH_HOLDS)
    judge.evaluate(WATCH_TEXTS)

    mission_id, stored = fly_mission_from_the_page(page, station)
    verdict = stored["verdict"]
    records = stored["records"]

    # The pre-descent packet in the rulebook's form, with the float's UTC time (set by the station).
    pre = stored["predescent_live"]
    line = judge.locator("#judge-predescent")
    depth = js_fixed(pre["depth_m"], 2).replace("-0.00", "0.00")  # the rulebook line has no negative zero
    expect(line).to_have_text(
        f"{pre['company_number']} {pre['time']} {js_fixed(pre['pressure_kpa'], 1)} kPa {depth} meters"
    )
    assert pre["time"].endswith(" UTC")
    assert pre["company_number"] == "EX42"
    expect(judge.locator("#judge-company")).to_have_text("company EX42")
    seen = judge.evaluate("[...window.judgeTexts]")
    assert any(t.startswith("mission in progress") for t in seen), seen  # during the dive
    assert any(t.startswith("downloading") for t in seen), seen

    # The graph: the dashboard's plot with the bands and hold windows, both ends of the float labelled,
    # and the seven packets of each hold marked on the end it is judged on (4 x 7 for two profiles).
    expect(judge.locator("#judge-graph")).to_have_attribute("data-marked", "28", timeout=10_000)
    plot = chart_summary(judge, "#judge-chart")
    assert plot["yReversed"]
    labels = [d["label"] for d in plot["datasets"]]
    for p in (1, 2):
        assert f"profile {p} · top of float" in labels and f"profile {p} · bottom of float" in labels, labels
    for key in ("surface", "deepBand", "shallowBand", "hold0", "hold3"):
        assert key in plot["annotations"], plot["annotations"]
    markers = judge.evaluate(MARKERS)
    assert [(m["profile"], m["kind"], len(m["points"])) for m in markers] == [
        (1, "deep_hold", 7),
        (1, "shallow_hold", 7),
        (2, "deep_hold", 7),
        (2, "shallow_hold", 7),
    ]
    by_hold = {
        (p["profile_id"], r["id"]): r["evidence"]
        for p in verdict["profiles"]
        for r in p["requirements"]
        if r["id"] in ("deep_hold", "shallow_hold")
    }
    for m in markers:  # each mark is a packet the station points out, on the judged end's depth
        end = "depth_bottom_m" if m["kind"] == "deep_hold" else "depth_top_m"
        expected = [{"x": e["time_s"], "y": e[end]} for e in by_hold[(m["profile"], m["kind"])]]
        assert m["points"] == expected
    expect(judge.locator("#judge-graph-key")).to_contain_text("deep hold at the float's bottom")

    # The download line names what the page shows.
    expect(judge.locator("#judge-progress")).to_have_text(
        re.compile(rf"^mission #{mission_id} downloaded at \d\d:\d\d:\d\d UTC · {len(records)} packets$")
    )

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
                f"{js_fixed(first['pressure_kpa'], 1)} kPa {js_fixed(first['depth_m'], 2)} meters"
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
    # Chart.js resizes its canvas on the next animation frame after the resize: wait for that, then
    # nothing may stick out sideways.
    judge.wait_for_function(
        "() => document.querySelector('#judge-chart').getBoundingClientRect().right"
        " <= document.documentElement.clientWidth + 1",
        timeout=10_000,
    )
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

    # A judge opening the page later sees the stored mission the same way: the pre-descent line from the
    # stored mission in UTC, the graph with its 28 marks.
    late = context.new_page()
    late.goto(station.url + "/judge/")
    expect(late.locator("#judge-verdict")).to_have_text("PASS" if verdict["pass"] else "FAIL")
    expect(late.locator(".hold-packets li")).to_have_count(judge.locator(".hold-packets li").count())
    expect(late.locator("#judge-predescent")).to_have_text(line.text_content() or "")
    expect(late.locator("#judge-predescent")).to_contain_text(" UTC ")
    expect(late.locator("#judge-graph")).to_have_attribute("data-marked", "28")
    assert late.evaluate(SIDEWAYS) <= 0
    context.close()

    # The dashboard: its stored pre-descent line in UTC (not float seconds), the mission listed with its
    # kind (float-sim: a rehearsal), GO time in UTC and verdict, and its plot with the same 28 marks.
    expect(page.locator("#mission-predescent")).to_contain_text(re.compile(r"EX42 \d+:\d\d:\d\d UTC "))
    option = page.locator("#mission-select option:checked")
    listed = rf"#{mission_id} · rehearsal · GO \d{{4}}-\d\d-\d\d \d\d:\d\d UTC"
    expect(option).to_contain_text(re.compile(listed))
    expect(option).to_contain_text("PASS" if verdict["pass"] else "FAIL")
    marks = page.evaluate(MARKERS.replace("#judge-chart", "#mission-chart"))
    assert [len(m["points"]) for m in marks] == [7, 7, 7, 7]

    # A phone (390 x 844): nothing scrolls sideways on the dashboard, /judge or /replay with a mission.
    phone = browser.new_context(viewport={"width": 390, "height": 844})
    for path, ready in (
        ("/", "#mission-view[data-mission-id]"),
        ("/judge/", "#judge-graph[data-marked='28']"),
        (f"/replay/?mission={mission_id}", "body[data-replay=ready]"),
    ):
        pg = phone.new_page()
        pg.goto(station.url + path)
        expect(pg.locator(ready)).to_have_count(1, timeout=20_000)
        assert pg.evaluate(SIDEWAYS) <= 0, f"{path} scrolls sideways at 390 px"
        screenshot(pg, f"42-phone-{path.strip('/').split('/')[0] or 'dashboard'}-390x844")
        pg.close()
    phone.close()
    assert not errors, errors
    assert mission_id
