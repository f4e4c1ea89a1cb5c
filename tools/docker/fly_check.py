"""The flight half of `make docker-check`: against a station running in a container, wait for the
float to report CONNECTED over REST, fly GO and check its ACK. Standard library only (it runs on the
host). Prints one JSON line with the figures; exit status 0 only when everything held.

Usage: python3 tools/docker/fly_check.py BASE_URL TOKEN [--timeout S]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import urllib.error
import urllib.request
from typing import Any

IDLE = ("CONNECTED", "CONNECTED_W_DATA")


def call(base: str, token: str, method: str, path: str) -> tuple[int, Any]:
    # The container sees the host as another computer: commands need the control token.
    req = urllib.request.Request(
        base + "/api/v1" + path, method=method, headers={"Authorization": f"Bearer {token}"}
    )
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.status, json.loads(r.read() or b"null")
    except urllib.error.HTTPError as exc:
        return exc.code, json.loads(exc.read() or b"null")


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("base")
    ap.add_argument("token")
    ap.add_argument("--timeout", type=float, default=240.0, help="seconds to wait for CONNECTED")
    args = ap.parse_args()
    t0 = time.monotonic()
    result: dict[str, Any] = {"pass": False}
    body: dict[str, Any] = {}
    while time.monotonic() - t0 < args.timeout:
        try:
            _, body = call(args.base, args.token, "GET", "/status")
        except (urllib.error.URLError, ConnectionError, TimeoutError, ValueError):
            time.sleep(0.5)  # the station is still starting
            continue
        state = (body.get("bridge") or {}).get("state")
        if state in IDLE and body.get("command") is None:
            break
        time.sleep(0.5)
    else:
        result["error"] = f"the float never reported CONNECTED within {args.timeout:g} s: {body}"
        print(json.dumps(result))
        return 1
    result["connected_after_s"] = round(time.monotonic() - t0, 1)
    result["state"] = body["bridge"]["state"]
    # float-sim restarting in a loop (the PID-1 bug) shows as serial disconnects
    result["serial_disconnects"] = body["serial"]["disconnects"]
    code, go = call(args.base, args.token, "POST", "/commands/GO")
    result["go_http"] = code
    result["go_ack"] = (go or {}).get("ack") if isinstance(go, dict) else None
    result["go_elapsed_ms"] = (go or {}).get("elapsed_ms") if isinstance(go, dict) else None
    if code != 200 or result["go_ack"] != "GO_RECVD":
        result["error"] = f"GO was not acknowledged: HTTP {code} {go}"
    elif result["serial_disconnects"]:
        result["error"] = "the serial link to float-sim dropped before GO (float-sim restarting?)"
    else:
        time.sleep(3)  # the mission is under way; the link must stay up
        _, after = call(args.base, args.token, "GET", "/status")
        result["serial_disconnects"] = after["serial"]["disconnects"]
        result["pass"] = after["serial"]["connected"] and after["serial"]["disconnects"] == 0
        if not result["pass"]:
            result["error"] = f"the serial link dropped after GO: {after['serial']}"
    print(json.dumps(result))
    return 0 if result["pass"] else 1


if __name__ == "__main__":
    sys.exit(main())
