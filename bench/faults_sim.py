"""float-sim for the fault matrix's rows: interactive (ESPB's serial over TCP, ESPA's console read for
its commits, on the simulated clock) and headless (`run --go`), both started through
float_station.testing, the one launcher of the tests and benches.

The ground truth for "executed" is ESPA's own console: FloatApp prints `# commit NAME seq N` whenever
it commits a command (float-sim forwards it on stderr, stamped with the simulated time).
"""

from __future__ import annotations

import contextlib
import queue
import re
import socket
import subprocess
import threading
import time
from pathlib import Path

from float_station.testing import SIM, FloatSim, headless_run, socket_lines

__all__ = ["CLOCK_RE", "COMMIT_RE", "CUT_EMPTY_RE", "SIM", "STAMP_RE", "InteractiveSim", "headless"]

COMMIT_RE = re.compile(r"^\[t=([0-9.]+)\] \[espa\] # commit (\w+) seq (\d+)")
STAMP_RE = re.compile(r"^\[t=([0-9.]+)\] ")
# ESPA's note for a replay cut at its first packet (1: the first record; 0: a STOP_DATA with no records)
CUT_EMPTY_RE = re.compile(r"\[espa\] # LISTENING aborted: packet [01] not delivered")
CLOCK_RE = re.compile(r"^\[t=[0-9.]+\] \[espa\] # ESPA ")  # ESPA's console answer to STATUS


class InteractiveSim:
    """An interactive float-sim: ESPB's serial line over TCP, ESPA's console (stderr) scanned for commits.

    The driver's clock is the simulation's: float-sim stamps every stderr line `[t=<sim s>]`, and a wait
    that seems over by the scaled wall clock is confirmed by a STATUS typed on ESPA's own console (its
    read-only state line comes back stamped). A sim that falls behind its --speed (a loaded machine) thus
    never makes the driver time out early, as the station's timeouts never expire early on a real float.
    """

    def __init__(self, speed: float, seed: int, sets: list[str], faults: list[str], data_dir: str) -> None:
        args = ["--seed", str(seed)]
        # float-sim paces the UART in wall-clock time: scaled with the speed (up to its 4 Mbaud), the
        # line carries in simulated time what ESPB's 115200 baud carries on the deck, so a bench run's
        # ten samples a second do not queue up ahead of the next ACK at 40x.
        args += ["--baud", str(min(4_000_000, int(115200 * speed)))]
        args += ["--espa-tcp-port", "0"]
        for s in sets:
            args += ["--set", s]
        for f in faults:
            args += ["--fault", f]
        self.speed = speed
        self.data_dir = Path(data_dir)
        # Its log on stderr (not --quiet): ESPA's console with the commits. Not tied to the parent
        # thread's life (--exit-with-parent): the matrix starts sims from worker threads.
        self.float_sim = FloatSim(
            *args,
            speed=speed,
            data_dir=self.data_dir,
            quiet=False,
            exit_with_parent=False,
            stderr=subprocess.PIPE,
        )
        self.proc = self.float_sim.proc
        assert self.proc.stderr is not None
        ready = self.float_sim.ready
        self._stamp = (0.0, time.monotonic())  # (sim s of the latest stamped line, wall when read)
        self._stamped = threading.Condition()
        self.commits: list[tuple[float, str, int]] = []
        self.console: list[str] = []
        threading.Thread(target=self._read_stderr, daemon=True).start()
        self.espa_console = socket.create_connection(("127.0.0.1", ready["espa_tcp_port"]), timeout=5)
        threading.Thread(target=self._drain_espa_console, daemon=True).start()
        self.sock = socket.create_connection(("127.0.0.1", ready["tcp_port"]), timeout=5)
        self.sock.settimeout(None)  # the line is silent while the float is under water
        self.lines: queue.Queue[tuple[float, str]] = queue.Queue()
        threading.Thread(target=self._read_serial, daemon=True).start()

    def sim_s(self) -> float:
        """The simulated time now, extrapolated from the latest stamp (exact after sync_clock())."""
        t, wall = self._stamp
        return t + (time.monotonic() - wall) * self.speed

    def sync_clock(self) -> float:
        """Ask ESPA's console for its state line and take the simulated time it is stamped with."""
        with self._stamped:
            before = len(self.console)
            with contextlib.suppress(OSError):
                self.espa_console.sendall(b"STATUS\n")
            end = time.monotonic() + 5.0
            while not any(CLOCK_RE.match(c) for c in self.console[before:]):
                left = end - time.monotonic()
                if left <= 0 or self.proc.poll() is not None:
                    break  # no answer (sim gone): fall back to the extrapolated clock
                self._stamped.wait(left)
        return self.sim_s()

    def _read_stderr(self) -> None:
        assert self.proc.stderr is not None
        for raw in self.proc.stderr:
            line = raw.rstrip("\n")
            with self._stamped:
                self.console.append(line)
                s = STAMP_RE.match(line)
                if s:
                    self._stamp = (float(s.group(1)), time.monotonic())
                self._stamped.notify_all()
            m = COMMIT_RE.match(line)
            if m:
                self.commits.append((float(m.group(1)), m.group(2), int(m.group(3))))

    def _drain_espa_console(self) -> None:
        # its output is on stderr too (stamped); a client that does not read only loses output
        with contextlib.suppress(OSError):
            while self.espa_console.recv(4096):
                pass

    def _read_serial(self) -> None:
        for raw in socket_lines(self.sock):
            text = raw.decode("utf-8", "replace").rstrip("\r")
            if text:
                self.lines.put((self.sim_s(), text))

    def send(self, line: str) -> None:
        self.sock.sendall(line.encode() + b"\n")

    def next_line(self, deadline_sim_s: float) -> tuple[float, str] | None:
        """The next serial line, or None once the simulated clock has passed the deadline."""
        while True:
            wait = (deadline_sim_s - self.sim_s()) / self.speed
            if wait <= 0 and self.sync_clock() >= deadline_sim_s:
                return None
            try:
                return self.lines.get(timeout=max(wait, 0.005))
            except queue.Empty:
                continue

    def close(self) -> None:
        for s in (self.sock, self.espa_console):
            with contextlib.suppress(OSError):
                s.close()
        self.float_sim.close()


def headless(sets: list[str], faults: list[str], seed: int | None, data_dir: str) -> tuple[dict, list[str]]:
    args = ["--csv", "none", "--data-dir", data_dir]
    if seed is not None:  # None: the scenario's own seed
        args += ["--seed", str(seed)]
    for s in sets:
        args += ["--set", s]
    for f in faults:
        args += ["--fault", f]
    return headless_run(*args)
