"""The flight half of `make docker-check`, run inside the station's container (`docker compose exec`
pipes it to the image's own python3): wait for the float to report CONNECTED, fly a whole mission
(GO, the dive, back with data), download it, read its CSV, open its replay page with every module the
page loads and the replay's events, open the judges' page, and fit float-sim's plant to the float's
flash log. Standard library only. Prints one JSON line with the figures; exit status 0 only when
everything held.

Usage: python3 - BASE_URL TOKEN FLASH_CSV [--connect-timeout S] [--mission-timeout S] < fly_check.py
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import re
import sys
import time
import urllib.error
import urllib.request
from typing import Any
from urllib.parse import urljoin, urlparse

IDLE = ("CONNECTED", "CONNECTED_W_DATA")
PAGE_REFS = re.compile(r"""(?:src|href)\s*=\s*["']([^"'#]+)["']""")
MODULE_REFS = re.compile(r"""(?:\bfrom\s*|\bimport\s*\(?\s*)["']([^"']+)["']""")


class CheckFailed(Exception):
    """One step did not hold; the message says which and what was seen."""


class Station:
    def __init__(self, base: str, token: str) -> None:
        self.base = base.rstrip("/")
        self.token = token

    def get(self, path: str, timeout: float = 30) -> tuple[int, str, bytes]:
        """(status, content type, body) of a GET on the station (a page or an API path)."""
        req = urllib.request.Request(self.base + path, headers=self._auth())
        try:
            with urllib.request.urlopen(req, timeout=timeout) as r:
                return r.status, r.headers.get("content-type", ""), r.read()
        except urllib.error.HTTPError as exc:
            return exc.code, exc.headers.get("content-type", ""), exc.read()

    def api(
        self, method: str, path: str, body: bytes | None = None, ctype: str = "", timeout: float = 60
    ) -> Any:
        headers = self._auth()
        if ctype:
            headers["Content-Type"] = ctype
        req = urllib.request.Request(self.base + "/api/v1" + path, data=body, method=method, headers=headers)
        try:
            with urllib.request.urlopen(req, timeout=timeout) as r:
                return json.loads(r.read() or b"null")
        except urllib.error.HTTPError as exc:
            raise CheckFailed(f"{method} {path}: HTTP {exc.code} {exc.read()[:400]!r}") from exc

    def _auth(self) -> dict[str, str]:
        return {"Authorization": f"Bearer {self.token}"} if self.token else {}


def wait_idle(st: Station, timeout: float, what: str) -> dict[str, Any]:
    """The status once the float is idle at the surface (no command running), polling every 0.5 s."""
    t0 = time.monotonic()
    body: dict[str, Any] = {}
    while time.monotonic() - t0 < timeout:
        try:
            body = st.api("GET", "/status", timeout=10)
        except (urllib.error.URLError, ConnectionError, TimeoutError, ValueError, CheckFailed):
            time.sleep(0.5)  # the station is still starting
            continue
        if (body.get("bridge") or {}).get("state") in IDLE and body.get("command") is None:
            return body
        time.sleep(0.5)
    raise CheckFailed(f"{what}: the float was not idle within {timeout:g} s: {body}")


def crawl(st: Station, page: str) -> dict[str, int]:
    """Every URL the page loads (scripts, styles, ES modules, recursively) with its HTTP status."""
    seen: dict[str, int] = {}
    todo = [page]
    while todo:
        url = todo.pop()
        path = urlparse(url).path
        if path in seen:
            continue
        code, kind, body = st.get(url)
        seen[path] = code
        if code != 200:
            continue
        text = body.decode("utf-8", errors="replace")
        refs = (
            PAGE_REFS.findall(text)
            if "html" in kind
            else MODULE_REFS.findall(text)
            if "javascript" in kind
            else []
        )
        for ref in refs:
            parts = urlparse(urljoin("http://station" + path, ref))
            if parts.netloc == "station" and not parts.path.startswith(("/api/", "/docs")):
                todo.append(parts.path)
    return seen


def fly(st: Station, args: argparse.Namespace, result: dict[str, Any]) -> None:
    t0 = time.monotonic()
    body = wait_idle(st, args.connect_timeout, "after start")
    result["connected_after_s"] = round(time.monotonic() - t0, 1)
    # float-sim restarting in a loop (the PID-1 bug) shows as serial disconnects
    if body["serial"]["disconnects"]:
        raise CheckFailed("the serial link to float-sim dropped before GO (float-sim restarting?)")

    # A team's flight: the station refuses GO while the float keeps the placeholder company EX01.
    company = json.dumps({"params": {"company": "DC01"}}).encode()
    st.api("POST", "/commands/COMPANY_SET", body=company, ctype="application/json")
    wait_idle(st, args.connect_timeout, "after COMPANY_SET")
    go = st.api("POST", "/commands/GO")
    result["go_ack"], result["go_elapsed_ms"] = go.get("ack"), go.get("elapsed_ms")
    if go.get("ack") != "GO_RECVD":
        raise CheckFailed(f"GO was not acknowledged: {go}")
    t_go = time.monotonic()
    after = wait_idle(st, args.mission_timeout, "the mission")
    result["mission_s"] = round(time.monotonic() - t_go, 1)
    if after["serial"]["disconnects"]:
        raise CheckFailed(f"the serial link dropped during the mission: {after['serial']}")

    mission = st.api("POST", "/missions/download", timeout=args.mission_timeout)
    mid = mission["id"]
    result.update(mission_id=mid, records=mission["record_count"], mate_pass=mission["mate_pass"])
    if not mission["complete"] or not mission["mate_pass"]:
        raise CheckFailed(f"mission {mid} stored incomplete or failing MATE: {mission}")

    code, _, csv_bytes = st.get(f"/api/v1/missions/{mid}.csv")
    rows = list(csv.DictReader(io.StringIO(csv_bytes.decode())))
    result["csv_rows"] = len(rows)
    if code != 200 or len(rows) != mission["record_count"]:
        raise CheckFailed(
            f"CSV of mission {mid}: HTTP {code}, {len(rows)} rows for {mission['record_count']} records"
        )

    for page in (f"/replay/?mission={mid}", "/judge/", "/"):
        loaded = crawl(st, page)
        missing = sorted(u for u, c in loaded.items() if c != 200)
        if missing or len(loaded) < 3:
            raise CheckFailed(f"page {page}: not served {missing} (of {len(loaded)})")
        result.setdefault("page_files", {})[page.split("?")[0]] = len(loaded)
    replay = st.api("GET", f"/missions/{mid}/replay")
    result["replay_events"] = len(replay.get("events") or [])
    if not result["replay_events"]:
        raise CheckFailed(f"the replay of mission {mid} has no events: {str(replay)[:300]}")

    fit(st, args.flash_csv, result)


def fit(st: Station, flash_csv: str, result: dict[str, Any]) -> None:
    """The fit on the float's flash log (what DUMP_LOG prints): the plant library loaded in the image."""
    with open(flash_csv, "rb") as f:
        log = f.read()
    job = st.api("POST", "/fit/csv?name=docker-check", body=log, ctype="text/csv")
    t0 = time.monotonic()
    while job["state"] == "running" and time.monotonic() - t0 < 300:
        time.sleep(0.5)
        job = st.api("GET", f"/fit/jobs/{job['id']}")
    result["fit_state"] = job["state"]
    result["fit_s"] = round(time.monotonic() - t0, 1)
    if job["state"] != "done":
        raise CheckFailed(f"the fit did not finish: {str(job)[:400]}")
    neutral = (job.get("report") or {}).get("parameters", {}).get("neutral_u_1_5m", {}).get("value")
    result["fit_neutral_u_1_5m"] = neutral
    code, kind, png = st.get(f"/api/v1/fit/jobs/{job['id']}/plot.png")
    if neutral is None or code != 200 or not png.startswith(b"\x89PNG"):
        raise CheckFailed(f"the fit's report or plot is missing: neutral {neutral}, plot HTTP {code} {kind}")


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("base")
    ap.add_argument("token")
    ap.add_argument("flash_csv", help="float-sim's flash log inside the container")
    ap.add_argument("--connect-timeout", type=float, default=240.0, help="seconds to wait for CONNECTED")
    ap.add_argument("--mission-timeout", type=float, default=600.0, help="seconds for GO to come back")
    args = ap.parse_args()
    result: dict[str, Any] = {"pass": False}
    try:
        fly(Station(args.base, args.token), args, result)
        result["pass"] = True
    except CheckFailed as exc:
        result["error"] = str(exc)
    print(json.dumps(result))
    return 0 if result["pass"] else 1


if __name__ == "__main__":
    sys.exit(main())
