"""Starts build/float-sim as the station's embedded default and waits for its ready line.

Its control channel (``--control-stdin``) stays open for the Simulator panel's drills (sim_control.py):
``send`` writes one line, and every later JSON event float-sim prints on stdout (drill replies, the
ground-truth lines) goes to ``on_event``, called from the reader thread."""

from __future__ import annotations

import json
import logging
import os
import secrets
import select
import subprocess
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

log = logging.getLogger(__name__)


class SimError(RuntimeError):
    pass


class SimProcess:
    def __init__(
        self,
        binary: Path,
        *,
        speed: float = 1.0,
        data_dir: Path | None = None,
        extra: tuple[str, ...] = (),
        truth_every_s: float = 0.5,
    ) -> None:
        self.binary = Path(binary)
        self.secret: str | None = None  # this run's TCP secret (start())
        self.truth_every_s = truth_every_s  # simulated seconds between ground-truth lines (0: none)
        self.on_event: Callable[[dict[str, Any]], None] | None = None
        self._stdin_lock = threading.Lock()
        self.speed = speed
        self.data_dir = data_dir
        self.extra = extra
        self.proc: subprocess.Popen[bytes] | None = None
        self.ready: dict[str, Any] = {}

    @property
    def url(self) -> str:
        return f"socket://127.0.0.1:{self.ready['tcp_port']}"

    def start(self, timeout_s: float = 15.0) -> str:
        if not self.binary.is_file() or not os.access(self.binary, os.X_OK):
            raise SimError(
                f"float-sim not found at {self.binary}: run `make build` (or pass --sim-binary / set "
                "FLOAT_SIM), or use --serial PATH to connect to a real ESPB"
            )
        args = [str(self.binary), "--tcp-port", "0", "--speed", f"{self.speed:g}", "--exit-with-parent"]
        if self.data_dir is not None:
            self.data_dir.mkdir(parents=True, exist_ok=True)
            args += ["--data-dir", str(self.data_dir)]
        args += ["--control-stdin"]
        if self.truth_every_s > 0:
            args += ["--truth-every", f"{self.truth_every_s:g}"]
        args += list(self.extra)
        # A new secret per run: float-sim serves its TCP port only to a connection that sends it first
        # (this station), so a web page's fetch to 127.0.0.1:<port> or another program cannot command it.
        self.secret = secrets.token_hex(16)
        env = {**os.environ, "FLOAT_SIM_TCP_SECRET": self.secret}
        self.proc = subprocess.Popen(
            args, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env
        )
        assert self.proc.stdout is not None
        deadline = time.monotonic() + timeout_s
        buf = b""
        while time.monotonic() < deadline:
            ready, _, _ = select.select([self.proc.stdout], [], [], 0.1)
            if ready:
                chunk = os.read(self.proc.stdout.fileno(), 4096)
                if not chunk:
                    break
                buf += chunk
                while b"\n" in buf:
                    line, buf = buf.split(b"\n", 1)
                    ev = _ready_event(line)
                    if ev is not None:
                        self.ready = ev
                        self._drain()
                        log.info("float-sim ready: %s", ev)
                        return self.url
            if self.proc.poll() is not None:
                break
        err = b""
        if self.proc.poll() is not None and self.proc.stderr is not None:
            err = self.proc.stderr.read() or b""
        self.stop()
        raise SimError(
            f"float-sim did not print its ready line within {timeout_s:g} s: {err.decode()[-500:]}"
        )

    def _drain(self) -> None:
        """Keep reading the sim's stdout/stderr so its pipes never fill and block it."""
        for stream, name in ((self.proc.stdout, "stdout"), (self.proc.stderr, "stderr")):  # type: ignore[union-attr]

            def pump(s: Any = stream, n: str = name) -> None:
                for line in iter(s.readline, b""):
                    ev = _event(line) if n == "stdout" else None
                    if ev is not None and self.on_event is not None:
                        try:
                            self.on_event(ev)
                        except Exception:  # noqa: BLE001 - a bad event must not stop the pump
                            log.exception("float-sim event %r not handled", line[:200])
                        continue
                    log.debug("float-sim %s: %s", n, line.decode(errors="replace").rstrip())

            threading.Thread(target=pump, name=f"float-sim-{name}", daemon=True).start()

    def send(self, line: str) -> None:
        """One control line to float-sim (a drill, a pace); SimError when it is not running."""
        p = self.proc
        if p is None or p.poll() is not None or p.stdin is None:
            raise SimError("float-sim is not running (it restarts by itself within a few seconds)")
        with self._stdin_lock:
            try:
                p.stdin.write(line.encode() + b"\n")
                p.stdin.flush()
            except (BrokenPipeError, OSError) as exc:
                raise SimError(f"float-sim's control channel is closed: {exc}") from exc

    def stop(self) -> None:
        p = self.proc
        if p is None or p.poll() is not None:
            return
        p.terminate()
        try:
            p.wait(timeout=1.5)  # the station's own SIGTERM must end within 5 s
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait(timeout=2)


def _event(line: bytes) -> dict[str, Any] | None:
    try:
        ev = json.loads(line)
    except (ValueError, RecursionError):
        return None
    return ev if isinstance(ev, dict) and isinstance(ev.get("event"), str) else None


def _ready_event(line: bytes) -> dict[str, Any] | None:
    ev = _event(line)
    if ev is not None and ev["event"] == "ready" and "tcp_port" in ev:
        return ev
    return None
