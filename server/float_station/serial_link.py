"""Bytes <-> lines on ESPB's USB serial port (or float-sim's TCP socket), with reconnect.

A reader thread owns all blocking reads and posts received lines to the event loop, so the loop never
blocks on the port. Writes go through a writer thread of their own, in priority order (serial_writer.py:
STOP first), never through a pool other work shares. When the port goes away the
thread keeps looking for it: the configured port first, then its stable /dev/serial/by-id name, then
(if that name has not come back within a few seconds) any other serial device that answers a STATUS
handshake like ESPB (an unplugged ESP32 may come back as another /dev/ttyUSB*).
"""

from __future__ import annotations

import asyncio
import contextlib
import glob
import logging
import os
import select
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import serial

from .protocol import STATUS_REQUEST, StatusLine, parse_line
from .serial_writer import Priority, SerialWriter


def settle(fut: asyncio.Future[None]) -> None:
    """Resolve ``fut`` unless it already is (a callback posted to the loop from another thread)."""
    if not fut.done():
        fut.set_result(None)


log = logging.getLogger(__name__)

BAUD = 115200
# A command line is ~100 bytes (9 ms at 115200 baud). A write still blocked after this (a stuck ESPB
# not draining its USB buffer) fails as LinkDown instead of holding the write and post locks, so the
# reader keeps journaling ESPB's lines (a STOP_RECVD) and STOP is not queued behind it forever.
WRITE_TIMEOUT_S = 1.0
MAX_LINE_BYTES = 4096  # longer than any ESPB line; flushed as a line so nothing is silently dropped

# (direction, text, ts) batches, posted to the event loop.
LineSink = Callable[[list[tuple[str, str, float]]], None]
StateSink = Callable[[bool, str | None], None]


class LinkDown(ConnectionError):
    """The serial link is down; nothing was sent."""


@dataclass
class PortFinder:
    """Where to look for ESPB. ``port`` is what the user gave (a device path or a pyserial URL)."""

    port: str
    by_id_dir: str = "/dev/serial/by-id"
    scan_globs: Sequence[str] = ("/dev/ttyUSB*", "/dev/ttyACM*")
    stable_path: str | None = field(default=None)
    # The embedded float-sim's per-run secret: the first line on its TCP port (never journaled).
    secret: str | None = field(default=None, repr=False)

    @property
    def is_device(self) -> bool:
        return "://" not in self.port

    def remember(self, opened: str) -> None:
        """Note the /dev/serial/by-id name of the device we opened: it survives re-enumeration."""
        if not self.is_device:
            return
        real = os.path.realpath(opened)
        for link in sorted(glob.glob(os.path.join(self.by_id_dir, "*"))):
            if os.path.realpath(link) == real:
                self.stable_path = link
                return

    def trusted(self, reconnect: bool) -> list[str]:
        """Ports opened without a handshake: a URL, the user's device at first, and afterwards only
        its stable by-id name (a re-enumerated /dev/ttyUSB0 may be another device)."""
        if not self.is_device:
            return [self.port]
        if not reconnect:
            return [self.port]
        return [self.stable_path] if self.stable_path else []

    def scan(self, reconnect: bool) -> list[str]:
        """Devices that might be ESPB after a re-plug; each must pass the STATUS handshake."""
        if not self.is_device or not reconnect:
            return []
        seen = {os.path.realpath(p) for p in self.trusted(reconnect) if os.path.exists(p)}
        out: list[str] = []
        paths = [self.port, *sorted(glob.glob(os.path.join(self.by_id_dir, "*")))]
        for pattern in self.scan_globs:
            paths += sorted(glob.glob(pattern))
        for p in paths:
            if not os.path.exists(p):
                continue
            real = os.path.realpath(p)
            if real not in seen:
                seen.add(real)
                out.append(p)
        return out


class SerialLink:
    """Owns the port. ``on_lines`` and ``on_state`` are called on the event loop."""

    def __init__(
        self,
        finder: PortFinder,
        loop: asyncio.AbstractEventLoop,
        on_lines: LineSink,
        on_state: StateSink,
        *,
        handshake_timeout_s: float = 2.0,
        retry_min_s: float = 0.2,
        retry_max_s: float = 2.0,
        stable_grace_s: float = 5.0,
    ) -> None:
        self.finder = finder
        self._loop = loop
        self._on_lines = on_lines
        self._on_state = on_state
        self._handshake_timeout_s = handshake_timeout_s
        self._retry = (retry_min_s, retry_max_s)
        # With ESPB's by-id name known, other devices are only asked after it has stayed away this
        # long: the name it left under may already be another device's (even another ESPB's, which
        # would answer the handshake), and udev brings the by-id link back within moments of a replug.
        self._stable_grace_s = stable_grace_s
        self._lost_at = 0.0
        self._serial: serial.SerialBase | None = None
        self._port: str | None = None
        self._write_lock = threading.Lock()
        self._post_lock = threading.Lock()  # orders a written line before the lines read after it
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.bytes_rx = 0
        self._ever_connected = False
        self.lines_rx = 0
        self._pending = b""  # bytes of ESPB's next line read during the handshake
        self._writer: SerialWriter | None = None

    @property
    def connected(self) -> bool:
        return self._serial is not None

    @property
    def port(self) -> str | None:
        return self._port

    def start(self) -> None:
        self._writer = SerialWriter(self._loop, self._write_blocking)
        self._thread = threading.Thread(target=self._run, name="espb-reader", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        if self._writer is not None:
            self._writer.stop()
        s = self._serial
        if s is not None:
            with contextlib.suppress(Exception):  # closing a dead port must not mask shutdown
                s.close()
        if self._thread is not None:
            self._thread.join(timeout=1.5)

    async def write_line(self, text: str, priority: Priority = Priority.OPERATOR) -> float:
        """Send one line (``\\n`` appended) on the write path; returns the time it was written."""
        if self._writer is None:
            raise LinkDown("serial link to ESPB is not started")
        try:
            fut = self._writer.submit(text, priority)
        except RuntimeError as exc:
            raise LinkDown(str(exc)) from exc
        try:
            return await asyncio.shield(fut)
        except RuntimeError as exc:  # the writer stopped with the line still queued
            raise LinkDown(str(exc)) from exc

    async def lines_in(self) -> None:
        """Returns once every line the reader had posted by now has been handled on the loop (the
        loop runs posted callbacks in order), so an ACK already read is never timed out."""
        fut: asyncio.Future[None] = self._loop.create_future()
        self._loop.call_soon_threadsafe(settle, fut)
        await fut

    # ---- reader thread ----------------------------------------------------------------------------

    def _write_blocking(self, text: str) -> float:
        # The reader posts nothing while a line is being written (_post_lock), so ESPB's reply to it,
        # however fast, is journaled after the line itself.
        with self._write_lock, self._post_lock:
            s = self._serial
            if s is None:
                raise LinkDown("serial link to ESPB is down")
            ts = time.time()
            try:
                s.write(text.encode() + b"\n")
                s.flush()
            except (serial.SerialException, OSError) as exc:
                raise LinkDown(f"serial write failed: {exc}") from exc
            self._post([("tx", text, ts)])
        return ts

    def _post(self, batch: list[tuple[str, str, float]]) -> None:
        with contextlib.suppress(RuntimeError):  # the loop closed during shutdown
            self._loop.call_soon_threadsafe(self._on_lines, batch)

    def _post_state(self, up: bool, port: str | None) -> None:
        with contextlib.suppress(RuntimeError):
            self._loop.call_soon_threadsafe(self._on_state, up, port)

    def _open(self, port: str) -> serial.SerialBase:
        # Non-blocking reads: the thread waits in select() and then takes whatever has arrived, so a
        # line is posted as soon as its newline is in (no read-size or timeout latency).
        s = serial.serial_for_url(
            port, baudrate=BAUD, timeout=0, write_timeout=WRITE_TIMEOUT_S, do_not_open=True
        )
        if isinstance(s, serial.Serial) and hasattr(s, "exclusive"):
            s.exclusive = True  # one owner of ESPB's port
        s.open()
        return s

    def _handshake(self, s: serial.SerialBase) -> tuple[list[tuple[str, str, float]], bytes] | None:
        """ESPB answers STATUS with its five-field line; anything else is not ESPB. Returns the lines
        exchanged (journaled once the port is attached) and the bytes after the last whole line (the
        start of ESPB's next line, which the reader continues), or None."""
        seen: list[tuple[str, str, float]] = []
        buf = b""
        deadline = time.monotonic() + self._handshake_timeout_s
        next_probe = 0.0
        while time.monotonic() < deadline and not self._stop.is_set():
            if time.monotonic() >= next_probe:
                s.write(STATUS_REQUEST.encode() + b"\n")
                seen.append(("tx", STATUS_REQUEST, time.time()))
                next_probe = time.monotonic() + 0.7
            buf += _read_available(s, 0.05)
            *lines, buf = buf.split(b"\n")
            found = False
            for raw in lines:  # every line of the chunk: what came with the STATUS reply is kept too
                text = raw.rstrip(b"\r").decode("utf-8", "replace")
                if text:
                    seen.append(("rx", text, time.time()))
                found = found or isinstance(parse_line(text, 0.0), StatusLine)
            if found:
                return seen, buf
        return None

    def _connect(self) -> bool:
        for port in self.finder.trusted(self._ever_connected):
            try:
                s = self._open(port)
                if self.finder.secret and port.startswith("socket://"):
                    s.write(self.finder.secret.encode() + b"\n")  # float-sim's first line: never journaled
            except (serial.SerialException, OSError, ValueError) as exc:
                log.debug("open %s failed: %s", port, exc)
                continue
            self._attach(s, port)
            return True
        waiting_for_stable = self.finder.stable_path is not None and (
            time.monotonic() - self._lost_at < self._stable_grace_s
        )
        if waiting_for_stable:
            return False
        for port in self.finder.scan(self._ever_connected):
            try:
                s = self._open(port)
            except (serial.SerialException, OSError, ValueError):
                continue
            try:
                found = self._handshake(s)
            except (serial.SerialException, OSError):
                found = None
            if found is not None:
                log.info("found ESPB on %s by STATUS handshake", port)
                exchanged, self._pending = found
                self._attach(s, port)
                self._post(exchanged)
                return True
            s.close()
        return False

    def _attach(self, s: serial.SerialBase, port: str) -> None:
        self.finder.remember(port)
        self._ever_connected = True
        with self._write_lock:
            self._serial = s
            self._port = port
        self._post_state(True, port)

    def _detach(self) -> None:
        self._lost_at = time.monotonic()
        with self._write_lock:
            s, self._serial = self._serial, None
        if s is not None:
            with contextlib.suppress(Exception):
                s.close()
        self._post_state(False, self._port)

    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                self._serve()
            except Exception:  # the reader must outlive any surprise; log it and start over
                log.exception("serial reader failed; reconnecting")
                if self._serial is not None:
                    self._detach()
                self._stop.wait(self._retry[1])

    def _serve(self) -> None:
        delay = self._retry[0]
        while not self._stop.is_set():
            if not self._connect():
                self._stop.wait(delay)
                delay = min(delay * 2, self._retry[1])
                continue
            delay = self._retry[0]
            self._read_until_gone()
            if not self._stop.is_set():
                self._detach()

    def _read_until_gone(self) -> None:
        s = self._serial
        assert s is not None
        buf, self._pending = self._pending, b""
        while not self._stop.is_set():
            try:
                chunk = _read_available(s, 0.1)
            except (serial.SerialException, OSError, ValueError, AttributeError, TypeError) as exc:
                # AttributeError/TypeError: pyserial's socket handler once the port is closed under it.
                log.info("serial link lost on %s: %s", self._port, exc)
                return
            if not chunk:
                continue
            now = time.time()
            self.bytes_rx += len(chunk)
            buf += chunk
            *lines, buf = buf.split(b"\n")
            if len(buf) > MAX_LINE_BYTES:
                lines.append(buf)
                buf = b""
            batch = []
            for raw in lines:
                text = raw.rstrip(b"\r").decode("utf-8", "replace")
                if text:
                    batch.append(("rx", text, now))
            if batch:
                self.lines_rx += len(batch)
                with self._post_lock:
                    self._post(batch)


def _read_available(s: serial.SerialBase, wait_s: float) -> bytes:
    """Wait up to ``wait_s`` for input, then return all bytes available (b"" if none)."""
    ready, _, _ = select.select([s.fileno()], [], [], wait_s)
    if not ready:
        return b""
    data = s.read(65536)
    if not data:
        # select() said readable but nothing came: the peer is gone (pty master closed).
        raise serial.SerialException("serial peer disconnected")
    return data
