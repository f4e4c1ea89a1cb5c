"""Issue 22 item 7: the embedded float-sim answers only its station. Its TCP port serves a connection
only after the per-run secret the station sends first; a web page's no-cors fetch (an HTTP POST whose
body is "\\nGO\\n") or any other client is closed unread and starts nothing. Real float-sim, real
station; a float-sim given as --serial socket://... (a bridge over TCP) is still served as before."""

from __future__ import annotations

import socket
import time
from pathlib import Path

from harness import RunningStation

from float_station.testing import FloatSim, socket_lines


def _raw(port: int, payload: bytes) -> bytes:
    got = b""
    with socket.create_connection(("127.0.0.1", port), timeout=3) as s:
        s.sendall(payload)
        s.settimeout(2.0)
        deadline = time.monotonic() + 3.0
        try:
            while time.monotonic() < deadline and (chunk := s.recv(4096)):
                got += chunk
        except TimeoutError:
            got += b"<still open>"
        if time.monotonic() >= deadline:
            got += b"<still open>"
    return got


def test_a_web_pages_post_to_the_sims_port_starts_nothing(sim_station: RunningStation) -> None:
    port = int(sim_station.station.sim.ready["tcp_port"])
    body = b"\nGO\n"
    http = (
        b"POST / HTTP/1.1\r\nHost: 127.0.0.1:" + str(port).encode() + b"\r\nContent-Type: text/plain\r\n"
        b"Origin: http://evil.example\r\nContent-Length: " + str(len(body)).encode() + b"\r\n\r\n" + body
    )
    assert _raw(port, http) == b"", "closed at once, nothing of ESPB's sent to it"
    assert _raw(port, b"STATUS\nGO\n") == b"", "a first line that is not the secret closes it too"
    time.sleep(1.5)
    journal = sim_station.http.get("/journal", params={"limit": 5000}).json()
    assert not any(j["text"] in ("GO", "GO_RECVD") for j in journal), "the float never saw GO"
    status = sim_station.status()
    assert status["serial"]["connected"] and status["bridge"]["state"].startswith("CONNECTED")
    assert not any("secret" in j["text"] or sim_station.station.sim.secret in j["text"] for j in journal)
    r = sim_station.http.post("/commands/PROFILE_GET")
    assert r.status_code == 200, r.text  # the station itself is still served


def test_a_sim_without_a_secret_still_serves_a_bridge_over_tcp(tmp_path: Path) -> None:
    with FloatSim(data_dir=tmp_path) as sim, socket.create_connection(("127.0.0.1", sim.tcp_port), 3) as s:
        s.sendall(b"STATUS\n")
        s.settimeout(5)
        assert any(b" | " in line for line in socket_lines(s)), "ESPB's STATUS line"
