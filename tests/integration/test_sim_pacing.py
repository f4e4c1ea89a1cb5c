"""float-sim's ESPB serial line is paced like a UART at 115 200 baud, 8N1 (10 bits a byte, so
11 520 bytes/s), both ways and over the pty the station opens; --unpaced moves bytes as fast as the
CPU does. Each transfer is ≥ 20 kB (about 2 s on the line) so that scheduling noise on a loaded
machine stays well inside the ±5 % tolerance."""

from __future__ import annotations

import os
import select
import subprocess
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest
from sim_harness import SIM, needs_sim

from float_station import protocol
from float_station.testing import FloatSim

pytestmark = [needs_sim, pytest.mark.sim]

BAUD = 115200
LINE_BPS = BAUD / 10  # 8N1
STATUS_REPLY = b" | AUTO_MODE_"  # in ESPB's five-field STATUS line


@contextmanager
def sim_pty(tmp_path: Path, *args: str) -> Iterator[int]:
    """float-sim (fast world, paced line unless told otherwise), its pty open raw, boot output read."""
    with FloatSim("--tcp-port", "0", *args, speed=20, data_dir=tmp_path / "sim") as sim:
        ready = sim.ready
        assert ready["baud"] == (0 if "--unpaced" in args else BAUD)
        fd = os.open(ready["pty"], os.O_RDWR | os.O_NOCTTY)
        try:
            read_until(fd, lambda buf: b"FLOAT_IDLE" in buf, 30)  # booted and homed
            read_until(fd, lambda buf: False, 0.3)  # and quiet
            yield fd
        finally:
            os.close(fd)


def read_until(fd: int, done: Callable[[bytes], bool], timeout: float) -> list[tuple[float, bytes]]:
    """(arrival time, bytes) chunks until ``done(everything so far)`` or the timeout."""
    chunks: list[tuple[float, bytes]] = []
    buf = b""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if select.select([fd], [], [], 0.05)[0]:
            data = os.read(fd, 65536)
            chunks.append((time.monotonic(), data))
            buf += data
            if done(buf):
                return chunks
    return chunks


def _replies(n: int) -> Callable[[bytes], bool]:
    return lambda buf: buf.count(STATUS_REPLY) >= n


def _lines(n: int) -> Callable[[bytes], bool]:
    return lambda buf: buf.count(b"\n") >= n


def test_espb_output_leaves_at_the_baud_rate(tmp_path: Path) -> None:
    # 500 STATUS lines (3.5 kB) ask for 500 replies (~30 kB): ESPB's output saturates the line. Each
    # gets one line: the status, or `ERR bridge_busy STATUS bridge queue full, the line was dropped`
    # when ESPB's queue is full (a flood like this one).
    with sim_pty(tmp_path) as fd:
        os.write(fd, b"STATUS\n" * 500)
        chunks = read_until(fd, _lines(500), 30)
    data = b"".join(c for _, c in chunks)
    total = len(data)
    assert data.count(b"\n") >= 500, "replies lost on a paced line"
    assert total >= 20_000
    # from the first chunk's arrival to the last's, the bytes after the first chunk
    elapsed = chunks[-1][0] - chunks[0][0]
    rate = (total - len(chunks[0][1])) / elapsed
    # Never faster than the line; a loaded machine may only make it slower (a stall near the end is
    # not made up).
    assert LINE_BPS * 0.8 <= rate <= LINE_BPS * 1.05, f"{rate:.0f} B/s over {elapsed:.2f} s"


def test_station_input_reaches_espb_at_the_baud_rate(tmp_path: Path) -> None:
    # 23 040 empty lines (ignored by ESPB) and a STATUS: 2 s on the line before ESPB can answer.
    payload = b"\n" * 23_040 + b"STATUS\n"
    with sim_pty(tmp_path) as fd:
        t0 = time.monotonic()
        os.write(fd, payload)
        chunks = read_until(fd, _replies(1), 30)
    assert chunks and STATUS_REPLY in b"".join(c for _, c in chunks)
    waited = chunks[-1][0] - t0
    on_the_line = len(payload) / LINE_BPS
    assert on_the_line * 0.95 <= waited <= on_the_line * 1.25, f"reply after {waited:.3f} s"


def test_unpaced_moves_bytes_much_faster_than_the_line(tmp_path: Path) -> None:
    # 100 replies (≤ 6.6 kB, within what a pty buffers): 0.57 s on a 115 200-baud line.
    with sim_pty(tmp_path, "--unpaced") as fd:
        t0 = time.monotonic()
        os.write(fd, b"STATUS\n" * 100)
        chunks = read_until(fd, _lines(100), 10)
    data = b"".join(c for _, c in chunks)
    assert data.count(b"\n") >= 100
    on_the_line = len(data) / LINE_BPS
    assert chunks[-1][0] - t0 < on_the_line / 2  # paced, it could not be under on_the_line


@pytest.mark.parametrize("baud", ["100", "115200.5", "fast", "5000000"])
def test_a_bad_baud_rate_is_refused_with_the_valid_range(baud: str) -> None:
    r = subprocess.run([str(SIM), "--baud", baud], capture_output=True, text=True, timeout=10)
    assert r.returncode == 2 and "--baud" in r.stderr and "4000000" in r.stderr, r.stderr


def test_espbs_error_lines_parse_into_their_result_and_subject(tmp_path: Path) -> None:
    """The C++ that prints ERR lines (ESPB's bridge, ESPA's refusals) and the station's parser agree
    on the grammar: each line's result and subject come out as the contract names them."""
    sent = {
        b"FOO\n": ("bad_line", None),
        b"TEST_FREQ\n": ("bad_line", "TEST_FREQ"),
        b"STATUS now\n": ("bad_line", "STATUS"),
        b"X" * 120 + b"\n": ("bad_line", None),
        b"SYRINGE_SET 1.5 10\n": ("refused", "SYRINGE_SET"),  # ESPB forwards it; ESPA refuses it
    }
    with sim_pty(tmp_path, "--unpaced") as fd:
        for line, (result, subject) in sent.items():
            os.write(fd, line)
            chunks = read_until(fd, lambda buf: b"ERR " in buf and buf.endswith(b"\n"), 20)
            text = next(
                x for x in b"".join(c for _, c in chunks).decode().splitlines() if x.startswith("ERR ")
            )
            err = protocol.parse_line(text, 0.0)
            assert isinstance(err, protocol.ErrorLine), text
            assert (err.result, err.command) == (result, subject), text
            assert err.detail and err.text == text
