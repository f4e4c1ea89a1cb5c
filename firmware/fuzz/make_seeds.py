#!/usr/bin/env python3
"""Writes the seed corpora in firmware/fuzz/corpus/ (re-run after a grammar change; small files).

command_line: one USB line per file, valid and invalid. mission_log: flash files (mode byte '0')
with valid CRC rows, torn tails, quotes and overlong lines, and single rows (mode byte '1').
frames / bridge / float_app: a few well-formed frames and chunk streams.
"""

from __future__ import annotations

import struct
from pathlib import Path

CORPUS = Path(__file__).resolve().parent / "corpus"
HEADER = (
    "company_number,profile_id,time_s,pressure_kpa,depth_m,phase,sensor_depth_m,seq,syringe_u,mission,kind,"
    "depth_top_m,depth_bottom_m,utc_ms,crc\r\n"
)


def crc16(data: bytes) -> int:
    """CRC-16/CCITT-FALSE, as fs::mission_log::crc16."""
    crc = 0xFFFF
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def row(seq: int, phase: str = "hold_deep", kind: str = "judge", utc: int = 0) -> str:
    body = f"EX01,1,{seq * 5:.2f},113.25,2.48,{phase},1.90,{seq},0.5120,1,{kind},1.98,2.48,{utc},"
    return body + f"{crc16(body.encode()):04X}\r\n"


LINES = [
    "GO",
    "STATUS",
    "  STOP  ",
    "",
    "LISTENING\t",
    "SYRINGE_SET 0.5 10",
    "SYRINGE_SET 1.5 10",
    "PARAMS 1.5 0.01 0.2",
    "PARAMS nan 1 1",
    "PARAMS_EXT 50 0.3",
    "TEST_FREQ 70000",
    "TEST_FREQ +1200",
    "TEST_STEPS -2147483648",
    "PID_HOLD 2.5 30",
    "PID_STEP 1e-3",
    "SURFACE_OFFSET 0.1",
    "PROFILE_SET 2 2.5 0.4 0.33 30 180 120",
    "TIME_SYNC 1767225600000",
    "TIME_SYNC 18446744073709551616",
    "COMPANY_SET EX01",
    'COMPANY_SET a"b',
    "go",
    "GO GO",
    "X" * 96,
]


def command_frame(cmd: int, seq: int, payload: bytes = b"") -> bytes:
    return struct.pack("<BBH", 1, cmd, seq) + payload.ljust(32, b"\0")


def reply_frame(kind: int, seq: int, text: str, flags: int = 0) -> bytes:
    return struct.pack("<BBHHBB", 1, kind, seq, 12450, flags, 0) + text.encode().ljust(240, b"\0")


def write(sub: str, name: str, data: bytes) -> None:
    d = CORPUS / sub
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data)


def main() -> None:
    for i, line in enumerate(LINES):
        write("command_line", f"line{i:02d}", line.encode())
    write("command_line", "stream", ("\r\n".join(LINES[:8]) + "\n").encode())

    log = HEADER + row(1, "pre_descent", "pre_descent") + row(2) + row(3, kind="event", utc=1767225600000)
    write("mission_log", "file_ok", b"0" + log.encode())
    write("mission_log", "file_torn_tail", b"0" + (log + row(4)[:30]).encode())
    write("mission_log", "file_no_newline", b"0" + (log + row(4)[:-1]).encode())
    write("mission_log", "file_no_crlf", b"0" + (log + row(4)[:-2]).encode())
    write("mission_log", "file_quotes", b"0" + (log + '"EX,01",1,"2"\r\n' + row(5)).encode())
    write("mission_log", "file_overlong", b"0" + (log + "9" * 260 + row(6)).encode())
    write("mission_log", "row_ok", b"1" + row(7).encode())
    write("mission_log", "row_quoted", b"1" + row(8).replace("hold_deep", '"hold,deep"').encode())

    write("frames", "go", command_frame(1, 1))
    write("frames", "syringe", command_frame(15, 2, struct.pack("<ff", 0.5, 10.0)))
    write("frames", "company", command_frame(22, 3, b"EX01"))
    write("frames", "reply_ack", reply_frame(2, 1, "GO_RECVD"))

    def chunk(op: int, data: bytes) -> bytes:
        return bytes([op, len(data)]) + data

    write(
        "bridge",
        "session",
        chunk(0x10, b"STATUS\n")
        + chunk(0x13, reply_frame(1, 0, "FLOAT_IDLE")[:200])
        + chunk(0x20, b"GO\r\n")
        + chunk(0x23, reply_frame(2, 1, "GO_RECVD")[:200])
        + chunk(0x33, reply_frame(3, 7, '{"seq":7}')[:200])
        + chunk(0x14, b"SYRINGE_SET 2 1\n"),
    )

    def cmd(op: int, number: int, seq: int, payload: bytes = b"") -> bytes:
        return bytes([op | 1]) + command_frame(number, seq, payload)

    write("float_app", "go_stop", cmd(0x40, 1, 1) + cmd(0x20, 13, 2))
    write("float_app", "profile_get", cmd(0x20, 22, 1, b"EX01") + cmd(0x20, 20, 2))
    write(
        "float_app",
        "settings",
        cmd(0x10, 8, 1, struct.pack("<fff", 1, 0.1, 0.2)) + cmd(0x10, 9, 2, b"\x10\x27"),
    )
    write("float_app", "listening", cmd(0xF0, 2, 1) + cmd(0xF0, 6, 2))


if __name__ == "__main__":
    main()
