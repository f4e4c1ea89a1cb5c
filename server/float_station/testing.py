"""Support shared by the tests (tests/) and the benchmarks (bench/): one of each helper, never a copy.

- ``FloatSim``: float-sim started as another program would (its ready line parsed, stopped on close),
  the one way tests and benches start an interactive float-sim;
- ``headless_run``: one headless mission (``float-sim run --go``), its JSON report and its log;
- ``free_port``: a TCP port free on loopback now;
- ``lan_address``: this computer's own non-loopback address, for tests that play "another computer";
- ``socket_lines``: the lines a socket receives, one by one;
- ``stop_process``: a child process terminated and reaped (killed if it will not stop);
- ``rows_main``: the command line of a bench that prints its rows as JSON;
- ``flash_seqs``: the seqs of every row of the float's flash log that a download must bring;
- ``name_the_team``: COMPANY_SET before GO, as a team does on deck (GO refuses the placeholder EX01).

It ships with the station so that `python bench/x.py` imports it like the tests do.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import json
import socket
import sqlite3
import subprocess
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from types import TracebackType
from typing import IO, Any

from . import contract_gen
from .settings import Settings
from .store import Store

SIM = Settings().sim_binary  # build/float-sim, or $FLOAT_SIM
FLASH_CSV = Path("flash") / "mission" / "current_profile.csv"  # in float-sim's --data-dir
REPLAYED_KINDS = frozenset(contract_gen.REPLAYED_KINDS)  # the rows LISTENING replays
TEAM_COMPANY = "EX42"  # the company number tests and benches fly (a float leaves the factory with EX01)


def rows_main(description: str, rows: Callable[[bool], Any], quick_help: str) -> int:
    """The command line of a bench that prints its result rows as JSON (``--quick``: a short run)."""
    ap = argparse.ArgumentParser(
        description=description, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--quick", action="store_true", help=quick_help)
    args = ap.parse_args()
    if not SIM.exists():
        print(f"error: {SIM} not built: run `make build`", file=sys.stderr)
        return 2
    print(json.dumps(rows(args.quick), indent=2))
    return 0


def free_port(host: str = "127.0.0.1") -> int:
    with socket.socket() as s:
        s.bind((host, 0))
        return int(s.getsockname()[1])


def socket_lines(sock: socket.socket) -> Iterator[bytes]:
    """Each line a socket receives (without its ``\n``), until the peer closes it or it fails."""
    buf = b""
    while True:
        try:
            chunk = sock.recv(4096)
        except OSError:
            return
        if not chunk:
            return
        buf += chunk
        *lines, buf = buf.split(b"\n")
        yield from lines


def stop_process(proc: subprocess.Popen[Any], timeout_s: float = 10.0) -> None:
    """Terminate a child (float-sim, a station) and reap it; killed if it does not exit in time."""
    if proc.poll() is not None:
        return
    proc.terminate()
    try:
        proc.wait(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def name_the_team(
    api: str, company: str = TEAM_COMPANY, headers: dict[str, str] | None = None, timeout_s: float = 60.0
) -> None:
    """COMPANY_SET through the station at ``api`` (its ``.../api/v1``), once the float is idle, then
    wait until the command cycle is free again, so the GO that follows is not refused as busy."""
    import httpx  # noqa: PLC0415 - the benches that never GO do not need it

    def free() -> bool:
        body = httpx.get(api + "/status", headers=headers, timeout=10).json()
        state = (body.get("bridge") or {}).get("state")
        return body.get("command") is None and state in ("CONNECTED", "CONNECTED_W_DATA")

    deadline = time.monotonic() + timeout_s
    while not free():
        if time.monotonic() > deadline:
            raise TimeoutError(f"the float was not idle within {timeout_s:g} s to set its company number")
        time.sleep(0.1)
    r = httpx.post(
        api + "/commands/COMPANY_SET", json={"params": {"company": company}}, headers=headers, timeout=30
    )
    if r.status_code != 200:
        raise RuntimeError(f"COMPANY_SET {company} answered {r.status_code}: {r.text}")
    while httpx.get(api + "/status", headers=headers, timeout=10).json().get("command") is not None:
        if time.monotonic() > deadline:
            raise TimeoutError("COMPANY_SET did not finish")
        time.sleep(0.05)


def lan_address() -> str | None:
    """An address of this computer that is not loopback (clients from it are 'other computers'): the
    outgoing interface's, else any non-loopback one of its name; None when it has none."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        try:
            s.connect(("192.0.2.1", 9))  # no packet is sent: this only picks the outgoing interface
            addr = str(s.getsockname()[0])
            if not addr.startswith("127."):
                return addr
        except OSError:
            pass
    try:
        names = socket.gethostbyname_ex(socket.gethostname())[2]
    except OSError:
        return None
    return next((a for a in names if not a.startswith("127.")), None)


def flash_seqs(data_dir: Path, *, previous: bool = False) -> set[int]:
    """Seqs of the replayable rows of float-sim's flash log; ``previous``: with the rotated-out file."""
    path = Path(data_dir) / FLASH_CSV
    files = [path.with_name(path.name + ".prev"), path] if previous else [path]
    seqs: set[int] = set()
    for name in files:
        if not name.exists():
            continue
        with name.open(newline="") as f:
            for row in csv.DictReader(f):
                if row.get("kind") in REPLAYED_KINDS and (row.get("seq") or "").isdigit():
                    seqs.add(int(row["seq"]))
    return seqs


class FloatSim:
    """float-sim as a separate program: ``args`` after the binary (``--speed``, ``--fault``, ...).

    ``ready`` is its ready line ({"event": "ready", "pty", "tcp_port", ...}); ``url`` the pyserial URL
    of ESPB's serial over TCP. ``stderr``: where its log goes (default: nowhere); ``stdin``: PIPE for
    ``--control-stdin``."""

    def __init__(
        self,
        *args: str,
        speed: float | None = None,
        data_dir: Path | None = None,
        quiet: bool = True,
        exit_with_parent: bool = True,
        stderr: int | IO[Any] | None = subprocess.DEVNULL,
        stdin: int | None = None,
        binary: Path = SIM,
    ) -> None:
        cmd = [str(binary), *args]
        if speed is not None:
            cmd += ["--speed", f"{speed:g}"]
        if data_dir is not None:
            cmd += ["--data-dir", str(data_dir)]
        if exit_with_parent:
            cmd.append("--exit-with-parent")
        if quiet:
            cmd.append("--quiet")
        self.proc = subprocess.Popen(cmd, stdin=stdin, stdout=subprocess.PIPE, stderr=stderr, text=True)
        assert self.proc.stdout is not None
        line = self.proc.stdout.readline()
        try:
            self.ready: dict[str, Any] = json.loads(line)
        except ValueError as exc:
            self.close()
            raise RuntimeError(f"float-sim printed no ready line: {line!r} ({' '.join(cmd)})") from exc
        if self.ready.get("event") != "ready":
            self.close()
            raise RuntimeError(f"float-sim's first line is not its ready line: {line!r}")

    @property
    def tcp_port(self) -> int:
        return int(self.ready["tcp_port"])

    @property
    def url(self) -> str:
        return f"socket://127.0.0.1:{self.tcp_port}"

    def close(self) -> None:
        stop_process(self.proc)

    def __enter__(self) -> FloatSim:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()


def headless_run(
    *args: str, binary: Path = SIM, timeout: float | None = None, prefix: Sequence[str] = ()
) -> tuple[dict[str, Any], list[str]]:
    """One headless mission, ``float-sim run --go <args>``: its JSON report and its log lines (stderr).
    ``prefix``: a command float-sim runs under (``taskset -c 0`` for a timing bench)."""
    cmd = [*prefix, str(binary), "run", "--go", *args]
    out = subprocess.run(cmd, check=False, capture_output=True, text=True, timeout=timeout)
    if out.returncode != 0:
        tail = "\n".join(out.stderr.splitlines()[-10:])
        raise RuntimeError(f"float-sim run failed ({out.returncode}): {' '.join(cmd)}\n{tail}")
    return json.loads(out.stdout), out.stderr.splitlines()


def seed_downloads(db: Path, missions: Sequence[Sequence[str]], port: str) -> None:
    """Stores each list of raw records as a downloaded mission, an hour apart from a day ago, with the
    journal lines the station writes (LISTENING, the records 10 ms apart, STOP_DATA) and stored a second
    after its last record, as the station stores one: each replay's session is then its own records.
    (Stored all at seeding time, the first mission's session would reach to now, over every download.)"""
    store = Store(db)
    t0 = time.time() - 86400
    for m, raws in enumerate(missions):
        start = t0 + m * 3600
        rows = [(start + 1 + i * 0.01, raw) for i, raw in enumerate(raws)]
        store.journal(start, "tx", "LISTENING")
        for ts, raw in rows:
            store.journal(ts, "rx", raw)
        store.journal(rows[-1][0] + 0.01, "rx", "STOP_DATA")
        store.flush()
        store.add_mission(
            started_at=start,
            complete=True,
            records=rows,
            predescent=None,
            predescent_live=None,
            predescent_live_at=None,
            port=port,
        )
    store.close()
    with contextlib.closing(sqlite3.connect(db)) as con, con:
        con.execute(
            "UPDATE missions SET stored_at = (SELECT max(received_at) + 1 FROM records"
            " WHERE records.mission_id = missions.id)"
        )
