"""Starts build/float-sim as the station's embedded default and waits for its ready line."""

from __future__ import annotations

import json
import logging
import os
import select
import subprocess
import threading
import time
from pathlib import Path
from typing import Any

log = logging.getLogger(__name__)


class SimError(RuntimeError):
    pass


class SimProcess:
    def __init__(
        self, binary: Path, *, speed: float = 1.0, data_dir: Path | None = None, extra: tuple[str, ...] = ()
    ) -> None:
        self.binary = Path(binary)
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
        args += list(self.extra)
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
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
                    log.debug("float-sim %s: %s", n, line.decode(errors="replace").rstrip())

            threading.Thread(target=pump, name=f"float-sim-{name}", daemon=True).start()

    def stop(self) -> None:
        p = self.proc
        if p is None or p.poll() is not None:
            return
        p.terminate()
        try:
            p.wait(timeout=3)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait(timeout=3)


def _ready_event(line: bytes) -> dict[str, Any] | None:
    try:
        ev = json.loads(line)
    except ValueError:
        return None
    if isinstance(ev, dict) and ev.get("event") == "ready" and "tcp_port" in ev:
        return ev
    return None
