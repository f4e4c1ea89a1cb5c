"""`float-station` flags: --serial for ESPB, --port for HTTP, the old spellings for one release
(with a warning), --version and the examples in --help."""

from __future__ import annotations

import subprocess
import sys
from importlib import metadata

import pytest

from float_station.cli import UsageError, _parser, serial_and_http_port, settings_from_args

CLI = [sys.executable, "-m", "float_station.cli"]


def _ports(*argv: str) -> tuple[str | None, int, list[str]]:
    return serial_and_http_port(_parser().parse_args(list(argv)))


def test_serial_names_the_device_and_port_the_http_port() -> None:
    assert _ports("serve", "--serial", "/dev/ttyUSB0", "--port", "8080") == ("/dev/ttyUSB0", 8080, [])
    assert _ports("--serial", "socket://10.0.0.2:5000") == ("socket://10.0.0.2:5000", 8000, [])
    assert _ports() == (None, 8000, [])  # embedded float-sim on the default port


@pytest.mark.parametrize(
    "device", ["/dev/ttyUSB0", "/dev/serial/by-id/usb-Silicon_Labs-if00", "socket://127.0.0.1:4000", "COM3"]
)
def test_the_old_port_device_spelling_still_works_with_a_warning(device: str) -> None:
    serial, http_port, warnings = _ports("serve", "--port", device)
    assert (serial, http_port) == (device, 8000)
    assert len(warnings) == 1 and f"use --serial {device}" in warnings[0]


def test_the_old_http_port_spelling_still_works_with_a_warning() -> None:
    serial, http_port, warnings = _ports("--serial", "/dev/ttyACM0", "--http-port", "9001")
    assert (serial, http_port) == ("/dev/ttyACM0", 9001)
    assert warnings == ["--http-port is deprecated: use --port 9001"]
    # the old pair together: device and HTTP port, two warnings
    serial, http_port, warnings = _ports("--port", "/dev/ttyUSB1", "--http-port", "8081")
    assert (serial, http_port, len(warnings)) == ("/dev/ttyUSB1", 8081, 2)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--serial", "/dev/ttyUSB0", "--port", "/dev/ttyUSB1"], "give the device once"),
        (["--port", "8080", "--http-port", "9090"], "disagree"),
        (["--port", "0"], "out of range: expected 1..65535"),
        (["--port", "70000"], "out of range: expected 1..65535"),
        (["--port", "-1"], "out of range"),
        (["--serial", " "], "--serial needs a device path"),
    ],
)
def test_contradictory_or_invalid_ports_are_refused(argv: list[str], message: str) -> None:
    with pytest.raises(UsageError, match=message):
        _ports(*argv)


def test_settings_carry_the_ports_and_the_warning_goes_to_stderr(capsys: pytest.CaptureFixture[str]) -> None:
    settings = settings_from_args(_parser().parse_args(["--port", "/dev/ttyUSB0"]))
    assert settings.port == "/dev/ttyUSB0" and settings.http_port == 8000 and not settings.embedded_sim
    assert "warning: --port /dev/ttyUSB0 as the serial device is deprecated" in capsys.readouterr().err


def test_serve_refuses_a_contradiction_before_starting_anything() -> None:
    r = subprocess.run(
        [*CLI, "serve", "--serial", "/dev/ttyUSB0", "--port", "/dev/ttyUSB1"],
        capture_output=True,
        text=True,
        timeout=30,
    )
    assert r.returncode == 2 and "give the device once, with --serial PATH" in r.stderr


def test_version_and_help_examples() -> None:
    r = subprocess.run([*CLI, "--version"], capture_output=True, text=True, timeout=30)
    assert r.returncode == 0 and r.stdout.strip() == f"float-station {metadata.version('float-station')}"
    for argv in ([], ["serve"]):
        r = subprocess.run([*CLI, *argv, "--help"], capture_output=True, text=True, timeout=30)
        assert r.returncode == 0
        assert "examples:" in r.stdout and "float-station --serial /dev/ttyUSB0" in r.stdout
        assert "--port N" in r.stdout and "--serial PATH" in r.stdout
