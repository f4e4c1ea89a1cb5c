"""float-sim --exit-with-parent: it stops when the process that started it dies, and keeps running
when that process is PID 1 (the station in a container with no init), which is not a dead parent."""

from __future__ import annotations

import json
import os
import shlex
import shutil
import signal
import socket
import subprocess
import time
from pathlib import Path

import pytest
from sim_harness import SIM, needs_sim

pytestmark = [needs_sim, pytest.mark.sim]


def _answers_status(tcp_port: int) -> bool:
    with socket.create_connection(("127.0.0.1", tcp_port), timeout=5) as s:
        s.sendall(b"STATUS\n")
        s.settimeout(5)
        buf = b""
        while b" | AUTO_MODE_" not in buf:  # ESPB's five-field status line, among boot log lines
            chunk = s.recv(4096)
            if not chunk:
                return False
            buf += chunk
        return True


def _pid_namespace_available() -> bool:
    if shutil.which("unshare") is None:
        return False
    r = subprocess.run(["unshare", "--pid", "--fork", "true"], capture_output=True, timeout=10)
    return r.returncode == 0


def _sim_args(tmp_path: Path) -> list[str]:
    return [str(SIM), "--tcp-port", "0", "--exit-with-parent", "--quiet", "--data-dir", str(tmp_path / "sim")]


@pytest.mark.skipif(not _pid_namespace_available(), reason="needs `unshare --pid` (root or user namespaces)")
def test_a_parent_that_is_pid_1_is_not_taken_for_a_dead_one(tmp_path: Path) -> None:
    # In a new PID namespace the shell is PID 1 and float-sim its child, as under `docker run` without
    # an init: getppid() is 1 from the start.
    script = f"{shlex.join(_sim_args(tmp_path))} & wait"
    proc = subprocess.Popen(
        ["unshare", "--pid", "--fork", "--kill-child", "sh", "-c", script], stdout=subprocess.PIPE, text=True
    )
    try:
        assert proc.stdout is not None
        ready = json.loads(proc.stdout.readline())
        assert ready["event"] == "ready"
        time.sleep(1.5)  # the old check stopped it at once; the station then restarted it forever
        assert proc.poll() is None, "float-sim stopped although its parent is alive"
        assert _answers_status(ready["tcp_port"])
    finally:
        proc.kill()  # --kill-child: the namespace's PID 1 and with it float-sim
        proc.wait(timeout=10)


def test_float_sim_stops_when_its_parent_is_killed(tmp_path: Path) -> None:
    # The shell starts float-sim and prints its pid; SIGKILL to the shell must take float-sim with it.
    script = f"{shlex.join(_sim_args(tmp_path))} & echo $!; wait"
    parent = subprocess.Popen(["sh", "-c", script], stdout=subprocess.PIPE, text=True)
    assert parent.stdout is not None
    # the shell's echo and float-sim's ready line share the pipe, in either order
    first, second = parent.stdout.readline(), parent.stdout.readline()
    pid_line, ready_line = (second, first) if first.startswith("{") else (first, second)
    sim_pid = int(pid_line)
    ready = json.loads(ready_line)
    assert ready["event"] == "ready" and _answers_status(ready["tcp_port"])
    parent.send_signal(signal.SIGKILL)
    parent.wait(timeout=10)
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        try:
            os.kill(sim_pid, 0)
        except ProcessLookupError:
            return  # gone (reaped by init or the subreaper)
        if _is_zombie(sim_pid):
            return
        time.sleep(0.05)
    os.kill(sim_pid, signal.SIGKILL)
    pytest.fail("float-sim kept running after its parent was killed")


def _is_zombie(pid: int) -> bool:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return True
    return stat.rsplit(")", 1)[1].split()[0] == "Z"
