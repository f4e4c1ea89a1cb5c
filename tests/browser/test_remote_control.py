"""The dashboard opened from another computer (issue 8 item 6): a station served on the LAN with a
control token, reached through this machine's non-loopback address so the station sees a client that
is not on its own computer. Watch only until the right token is entered; a wrong one is refused,
said so, and not kept; with the right one a click on GO is acknowledged by the float."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import httpx
import pytest
from playwright.sync_api import Browser, Locator, Page, expect

from float_station.testing import lan_address

from .conftest import SIM_BIN, SIM_SPEED, STATION_BIN, Station, screenshot, started_stations
from .test_dashboard import confirm_and_send, name_the_team, wait_for_idle_float

pytestmark = pytest.mark.browser

TOKEN = "deck-token-7f3a"
TOKEN_KEY = "float-station.control-token"  # web/src/api.js


LAN = lan_address()
needs_lan = pytest.mark.skipif(
    LAN is None, reason="this machine has no non-loopback IPv4 address to play 'another computer' from"
)


@dataclass
class LanStation(Station):
    """float-station --host 0.0.0.0 [--token T]: the real program, reached at LAN or loopback."""

    token: str | None = None
    address: str = "127.0.0.1"

    @property
    def url(self) -> str:
        return f"http://{self.address}:{self.port}"

    @property
    def local_url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def command(self) -> list[str]:
        return [*super().command(), "--host", "0.0.0.0", *(["--token", self.token] if self.token else [])]

    def environment(self) -> dict[str, str]:
        return {k: v for k, v in super().environment().items() if k != "FLOAT_STATION_TOKEN"}

    def sent_lines(self) -> list[str]:
        """Every line the station wrote to ESPB (its journal, asked from the station's own computer)."""
        r = httpx.get(f"{self.local_url}/api/v1/journal", params={"limit": 5000}, timeout=10)
        return [j["text"] for j in r.json() if j["direction"] == "tx"]


@pytest.fixture
def lan_station(tmp_path: Path) -> Iterator[Callable[..., LanStation]]:
    if not STATION_BIN.exists() or not SIM_BIN.exists():
        pytest.fail(f"{STATION_BIN} or {SIM_BIN} is missing; pip install -e . and cmake --build build")
    with started_stations(tmp_path, LanStation, "lan") as start_one:

        def start(token: str | None) -> LanStation:
            assert LAN is not None
            station: LanStation = start_one(SIM_BIN, SIM_SPEED, token=token, address=LAN)
            return station

        yield start


@pytest.fixture
def open_page(browser: Browser) -> Iterator[Callable[[str], Page]]:
    """A page in its own browser context (its own sessionStorage: another laptop, or another tab)."""
    contexts = []
    errors: list[str] = []

    def open_(url: str) -> Page:
        context = browser.new_context(viewport={"width": 1366, "height": 900})
        contexts.append(context)
        pg = context.new_page()
        pg.on("pageerror", lambda e: errors.append(str(e)))
        pg.goto(url + "/")
        return pg

    yield open_
    for c in contexts:
        c.close()
    assert not errors, f"uncaught errors in the page: {errors}"


def go_button(page: Page) -> Locator:
    return page.locator("#primary-commands button[data-command=GO]")


def post_from_page(page: Page, path: str) -> dict:
    """A command sent by the page's own JavaScript, the way any script on that laptop could."""
    return page.evaluate(
        """async (path) => {
            const r = await fetch(path, {method: "POST"});
            return {status: r.status, body: await r.json()};
        }""",
        path,
    )


@needs_lan
def test_dashboard_from_another_computer_commands_only_with_the_right_token(
    lan_station: Callable[..., LanStation], open_page: Callable[[str], Page]
) -> None:
    station = lan_station(TOKEN)

    # On the station's own computer the page may command without a token.
    local = open_page(station.local_url)
    expect(local.locator("#access")).to_have_attribute("data-control", "local")
    expect(local.locator("#access-mode")).to_have_text("Control: this computer — commands allowed")
    expect(local.locator("#token-form")).to_be_hidden()

    # From "another computer" (this machine's LAN address): watch only, everything disabled.
    page = open_page(station.url)
    wait_for_idle_float(page)
    expect(page.locator("#access")).to_have_attribute("data-control", "watch-only")
    expect(page.locator("#access-mode")).to_have_text("Watch only — commands are disabled")
    expect(page.locator("#command-heading")).to_have_text("Commands — watch only")
    expect(go_button(page)).to_be_disabled()
    expect(page.locator("#primary-commands button[data-command=STOP]")).to_be_disabled()
    expect(page.locator("#command-list button[data-command=DEBUG]")).to_be_disabled()
    expect(page.locator("#token-form")).to_be_visible()
    screenshot(page, "20-remote-watch-only")
    # Watching works: the status line and the float's state arrive over the WebSocket.
    expect(page.locator("#status-line")).to_contain_text("AUTO_MODE_")

    # The station itself refuses a command from this browser, whatever the page shows.
    refused = post_from_page(page, "/api/v1/commands/GO")
    assert refused["status"] == 401 and "control token" in refused["body"]["detail"]

    # A wrong token: said so, still watch only, not kept.
    page.locator("#control-token").fill("not-the-token")
    page.locator("#token-submit").click()
    expect(page.locator("#token-error")).to_have_text(
        "Wrong control token: the station refused it. Still watch only."
    )
    expect(page.locator("#control-token")).to_have_attribute("aria-invalid", "true")
    expect(page.locator("#access")).to_have_attribute("data-control", "watch-only")
    expect(go_button(page)).to_be_disabled()
    assert page.evaluate("(k) => sessionStorage.getItem(k)", TOKEN_KEY) is None
    screenshot(page, "21-remote-wrong-token")

    # The right token: commands enabled, kept for this tab.
    page.locator("#control-token").fill(TOKEN)
    page.locator("#control-token").press("Enter")
    expect(page.locator("#access")).to_have_attribute("data-control", "token")
    expect(page.locator("#access-mode")).to_have_text("Control: with the control token (kept for this tab)")
    expect(page.locator("#token-error")).to_have_text("")
    expect(page.locator("#control-token")).to_have_value("")  # not left on screen
    assert page.evaluate("(k) => sessionStorage.getItem(k)", TOKEN_KEY) == TOKEN
    expect(go_button(page)).to_be_enabled()

    name_the_team(page)  # the station refuses GO with the placeholder EX01
    confirm_and_send(page, "GO")
    expect(page.locator("#command-result")).to_contain_text("GO_RECVD", timeout=10_000)
    assert station.sent_lines().count("GO") == 1  # the refused attempt never reached ESPB
    screenshot(page, "22-remote-go-acknowledged")

    # A reload of the tab keeps the token; another browser (its own storage) starts watch only.
    page.reload()
    expect(page.locator("#access")).to_have_attribute("data-control", "token")
    other = open_page(station.url)
    expect(other.locator("#access")).to_have_attribute("data-control", "watch-only")

    # Forgetting the token goes back to watch only.
    page.locator("#token-forget").click()
    expect(page.locator("#access")).to_have_attribute("data-control", "watch-only")
    expect(go_button(page)).to_be_disabled()
    assert page.evaluate("(k) => sessionStorage.getItem(k)", TOKEN_KEY) is None

    # The station restarted with another token: the kept one is dropped on reconnection, and said so.
    page.locator("#control-token").fill(TOKEN)
    page.locator("#token-submit").click()
    expect(page.locator("#access")).to_have_attribute("data-control", "token")
    station.stop()
    station.token = "the-next-token"
    station.start()
    expect(page.locator("#token-error")).to_contain_text("no longer accepted", timeout=20_000)
    expect(page.locator("#access")).to_have_attribute("data-control", "watch-only")
    expect(go_button(page)).to_be_disabled()
    assert page.evaluate("(k) => sessionStorage.getItem(k)", TOKEN_KEY) is None


@needs_lan
def test_lan_station_without_a_token_says_how_to_allow_commands(
    lan_station: Callable[..., LanStation], open_page: Callable[[str], Page]
) -> None:
    station = lan_station(None)
    page = open_page(station.url)
    expect(page.locator("#access")).to_have_attribute("data-control", "watch-only")
    # No token could help: no field, but the way to fix it.
    expect(page.locator("#token-form")).to_be_hidden()
    expect(page.locator("#access-detail")).to_contain_text("ask the operator")
    expect(page.locator("#access-detail")).to_contain_text("with a control token (--token")
    expect(go_button(page)).to_be_disabled()
    refused = post_from_page(page, "/api/v1/commands/GO")
    assert refused["status"] == 403 and "watch but not command" in refused["body"]["detail"]
