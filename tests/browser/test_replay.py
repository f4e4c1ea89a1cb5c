"""Issue 14 items 6 and 7 in headless Chromium against the real station and float-sim: a mission flown
on the simulated float shows float-sim's ground truth as a dashed overlay with its own legend; the
stored mission replays on its own page, marked as a replay, with play/pause, 1–50x and a time slider;
the status bar, live view, event log and judges' plot move as they did; the replay page sends nothing
and opens no connection to the live event stream."""

from __future__ import annotations

import time

import pytest
from playwright.sync_api import Browser, Page, expect

from float_station.testing import TEAM_COMPANY

from .conftest import SIM_SPEED, Station, screenshot
from .test_mission import chart_summary

pytestmark = pytest.mark.browser

MISSION_S = 600 / SIM_SPEED + 120  # with room for a loaded machine


def fly_mission(station: Station) -> dict:
    """GO and LISTENING over REST (the page's own flight is test_mission's): the stored mission."""
    deadline = time.monotonic() + 60
    while (station.api("GET", "/status").json()["bridge"] or {}).get("state") not in (
        "CONNECTED",
        "CONNECTED_W_DATA",
    ):
        assert time.monotonic() < deadline, "the float never came up"
        time.sleep(0.2)
    # Downloaded here with LISTENING (the automatic download is test_guided_run's).
    assert station.api("PUT", "/auto-download", json={"enabled": False}).status_code == 200
    setup = (
        ("CONTROLLER_SET", {"params": {"name": "cascade"}}),
        ("COMPANY_SET", {"params": {"company": TEAM_COMPANY}}),  # GO refuses the placeholder EX01
        ("GO", None),
    )
    for name, body in setup:
        for _ in range(50):  # the station's own TIME_SYNC may be in flight: wait it out
            r = station.api("POST", f"/commands/{name}", json=body)
            if r.status_code != 409:
                break
            time.sleep(0.2)
        assert r.status_code == 200, r.text
        while station.api("GET", "/status").json()["command"] is not None:
            time.sleep(0.2)
            assert time.monotonic() < deadline + MISSION_S
    r = station.api("POST", "/missions/download", params={"timeout_s": 120})
    assert r.status_code == 200, r.text
    return r.json()


def test_truth_overlay_and_replay_of_a_flown_mission(page: Page, browser: Browser, station: Station) -> None:
    mission = fly_mission(station)
    page.reload()
    mv = page.locator("#mission-view")
    expect(mv).to_have_attribute("data-mission-id", str(mission["id"]), timeout=15_000)

    # Truth overlay: off by default, two dashed series with their own legend entries when ticked.
    page.locator("#truth-toggle").check()
    expect(mv).to_have_attribute("data-overlay", "true", timeout=10_000)
    sets = chart_summary(page, "#mission-chart")["datasets"]
    truth = [d for d in sets if d["label"].startswith("float-sim ground truth")]
    assert [d["label"] for d in truth] == [
        "float-sim ground truth · top of float",
        "float-sim ground truth · bottom of float",
    ]
    assert all(d["points"] > 100 for d in truth)
    dashed = page.evaluate(
        "Chart.getChart(document.querySelector('#mission-chart')).data.datasets"
        ".filter((d) => d.overlay).map((d) => d.borderDash.length > 0)"
    )
    assert dashed == [True, True]
    legend = page.evaluate(
        "Chart.getChart(document.querySelector('#mission-chart')).legend.legendItems.map((i) => i.text)"
    )
    assert "float-sim ground truth · top of float" in legend
    screenshot(page.locator("#mission-view"), "mission-truth-overlay")
    page.locator("#truth-toggle").uncheck()
    expect(mv).to_have_attribute("data-overlay", "false")

    # Replay: its own tab, from the stored mission.
    link = page.locator("#replay-link")
    expect(link).to_have_attribute("href", f"replay/?mission={mission['id']}")
    journal_before = [
        j for j in station.api("GET", "/journal", params={"limit": 5000}).json() if j["direction"] == "tx"
    ]
    context = browser.new_context(viewport={"width": 1366, "height": 900})
    rp = context.new_page()
    requests: list[tuple[str, str]] = []
    sockets: list[str] = []
    rp.on("request", lambda r: requests.append((r.method, r.url)))
    rp.on("websocket", lambda ws: sockets.append(ws.url))
    errors: list[str] = []
    rp.on("pageerror", lambda e: errors.append(str(e)))
    try:
        rp.goto(f"{station.url}/replay/?mission={mission['id']}")
        expect(rp.locator("body")).to_have_attribute("data-replay", "ready", timeout=15_000)
        banner = rp.locator("#replay-banner")
        expect(banner).to_contain_text(f"REPLAY of mission #{mission['id']}")
        expect(banner).to_contain_text("nothing can be sent")
        expect(rp.locator("#command-panel")).to_have_count(0)
        expect(rp.locator(".replay-badge").first).to_be_visible()
        controls = rp.locator("#replay-controls")
        assert float(controls.get_attribute("data-position")) == 0.0
        expect(rp.locator("#status-bar [data-field=state]")).to_have_text("—")  # nothing yet at 0:00

        # Play at 50x: the status bar fills from the session's STATUS lines, time moves on.
        rp.locator("#replay-speed").fill("50")
        expect(rp.locator("#replay-speed-value")).to_have_text("50×")
        rp.locator("#replay-play").click()
        expect(controls).to_have_attribute("data-playing", "true")
        expect(rp.locator("#status-bar [data-field=state]")).not_to_have_text("—", timeout=10_000)
        rp.wait_for_timeout(1500)
        rp.locator("#replay-play").click()  # pause
        expect(controls).to_have_attribute("data-playing", "false")
        held = float(controls.get_attribute("data-position"))
        assert held > 20  # 1.5 s at 50x
        rp.wait_for_timeout(700)
        assert float(controls.get_attribute("data-position")) == held  # paused: time stands still

        # The slider to the end: the download has happened, the judges' plot holds every record and
        # the final verdict; the event log holds the session's GO.
        duration = rp.evaluate("window.floatReplay.timeline.duration")
        rp.locator("#replay-slider").fill(str(duration))
        mission_view = rp.locator("#mission-view")
        expect(mission_view).to_have_attribute("data-records", str(mission["record_count"]), timeout=10_000)
        expect(rp.locator("#verdict")).to_have_text("PASS" if mission["mate_pass"] else "FAIL")
        expect(rp.locator("#log-list")).to_contain_text("GO accepted")
        replayed = chart_summary(rp, "#mission-chart")
        assert sum(d["points"] for d in replayed["datasets"]) > 20
        screenshot(rp, "replay-end")

        # And back to the start: an empty state again.
        rp.locator("#replay-slider").fill("0")
        expect(mission_view).to_have_attribute("data-records", "0")
        expect(rp.locator("#status-bar [data-field=state]")).to_have_text("—")
    finally:
        context.close()
    assert not errors, errors
    assert sockets == []  # the replay never joined the live event stream
    assert [m for m, _ in requests if m != "GET"] == []  # nor sent anything
    journal_after = [
        j for j in station.api("GET", "/journal", params={"limit": 5000}).json() if j["direction"] == "tx"
    ]
    # Nothing but the station's own polls and clock sync reached ESPB meanwhile.
    new = [j["text"].split()[0] for j in journal_after if j not in journal_before]
    assert set(new) <= {"STATUS", "TIME_SYNC"}, new
