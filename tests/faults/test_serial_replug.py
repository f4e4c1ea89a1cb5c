"""Serial faults: ESPB's USB cable pulled and plugged back 20 times during a mission and during a
download. The real station (app, Station, SerialLink, SQLite journal) on float-sim's real pty; float-sim
hangs the pty up on `unplug` and comes back on `replug` under the same or a new /dev/pts name, with its
by-id link moved like udev's. The station must find ESPB again by itself every time, say so on REST and
WebSocket, journal every line the port delivered exactly once, and end with every flash record."""

from __future__ import annotations

import asyncio
import concurrent.futures
import os
import select
import socket
import threading
import tty
from pathlib import Path
from typing import Any

import faults_serial
import pytest

from float_station.serial_link import PortFinder, SerialLink

pytestmark = [
    pytest.mark.long_pole(60),
    pytest.mark.sim,
    pytest.mark.timeout(120),
]

CYCLES = 20


def _look(seen: dict[str, Any]) -> faults_serial.Inspect:
    def inspect(r: Any) -> None:
        seen["status"] = r.status()["serial"]
        seen["serial_events"] = r.events.of_type("serial")
        seen["names"] = list(r.names)
        seen["by_id"] = str(r.sim.link)

    return inspect


def _assert_station_saw_every_replug(row: dict[str, Any], seen: dict[str, Any]) -> None:
    assert row["replugs"] == CYCLES, row["notes"]
    # REST: counted, and connected again at the end
    st = seen["status"]
    assert st["connected"] and st["state"] == "connected"
    assert st["disconnects"] == CYCLES and st["reconnects"] == CYCLES
    assert st["last_connect_at"] > st["last_disconnect_at"]
    # WebSocket: every drop announced as "reconnecting", every return as connected, in turn
    events = seen["serial_events"]
    downs = [e for e in events if not e["connected"]]
    assert len(downs) == CYCLES and all(e["state"] == "reconnecting" for e in downs)
    assert row["ws_serial_up"] == CYCLES
    ups_after = [e for e in events[events.index(downs[0]) :] if e["connected"]]
    assert [e["reconnects"] for e in ups_after] == list(range(1, CYCLES + 1))
    # ESPB came back under new /dev/pts names too, and was found again under its stable (by-id) link
    assert row["new_names"] >= CYCLES // 2
    assert {e["port"] for e in ups_after} == {seen["by_id"]}
    assert st["port"] == seen["by_id"]


def _assert_nothing_journaled_lost(row: dict[str, Any]) -> None:
    # float-sim's transcript of what its side of the port delivered, line by line, against the journal
    assert row["journal_lines"] > 0
    assert row["journal_missing"] == 0, "lines ESPB delivered that the journal lacks"
    assert row["journal_extra"] == 0, "journaled lines the port never delivered (or twice)"
    assert row["duplicates"] == 0


def _assert_every_command_settled_once(row: dict[str, Any]) -> None:
    # the station's commands against ESPA's own commit log: none run twice, none accepted and lost
    assert row["commands"] > 0 and row["committed"] > 0
    assert row["lost_commands"] == 0


def _assert_every_record(row: dict[str, Any]) -> None:
    assert row["download_complete"], row["notes"]
    assert row["flash_records"] > 0
    assert row["records"] == row["flash_records"]
    assert row["records_lost"] == 0


@pytest.mark.parametrize("find_by", ["by-id", "handshake"])
def test_20_replugs_during_a_mission(tmp_path: Path, find_by: str) -> None:
    seen: dict[str, Any] = {}
    row = faults_serial.replug_during_mission(tmp_path, CYCLES, inspect=_look(seen), find_by=find_by)
    assert row["notes"] == [], "every replug must fall while the float is on its mission"
    _assert_station_saw_every_replug(row, seen)
    _assert_nothing_journaled_lost(row)
    _assert_every_command_settled_once(row)
    _assert_every_record(row)


def test_20_replugs_during_a_download(tmp_path: Path) -> None:
    seen: dict[str, Any] = {}
    row = faults_serial.replug_during_download(tmp_path, CYCLES, inspect=_look(seen))
    _assert_station_saw_every_replug(row, seen)
    _assert_nothing_journaled_lost(row)
    _assert_every_command_settled_once(row)
    _assert_every_record(row)
    # each cut replay was resumed: one LISTENING and a LISTENING_FROM after every replug (at least)
    assert any(n.startswith("download attempts: ") and int(n.split(": ")[1]) > CYCLES for n in row["notes"])


def test_unplug_hangs_up_the_pty_and_replug_moves_the_by_id_link(tmp_path: Path) -> None:
    """float-sim's side of it, on its own: what the station's tests rely on."""
    sim = faults_serial.PluggableSim(tmp_path, speed=10)
    try:
        first = sim.ready["pty"]
        assert os.path.realpath(sim.link) == first
        fd = os.open(first, os.O_RDWR | os.O_NOCTTY)
        sim.unplug()
        assert not sim.link.exists(), "the by-id link goes with the device"
        # the station's side hangs up, as on a yanked USB cable: readable, then end of file or EIO
        assert select.select([fd], [], [], 5)[0] == [fd]
        try:
            data = os.read(fd, 100)
        except OSError:
            data = b""
        assert data == b""
        os.close(fd)
        again = sim.replug(new_name=True)["pty"]
        assert again != first and os.path.realpath(sim.link) == again
    finally:
        sim.close()


def test_unplugged_the_tcp_port_refuses_connections_and_replugged_takes_them_again(tmp_path: Path) -> None:
    """A pulled USB device does not open: while unplugged float-sim's TCP port refuses a connect (it
    used to accept and close at once, which the station counted as dozens of reconnects), and after
    the replug the same port answers again."""
    sim = faults_serial.PluggableSim(tmp_path, speed=10)
    try:
        port = sim.ready["tcp_port"]
        socket.create_connection(("127.0.0.1", port), timeout=5).close()
        sim.unplug()
        with pytest.raises(ConnectionRefusedError):
            socket.create_connection(("127.0.0.1", port), timeout=5)
        sim.replug(new_name=False)
        socket.create_connection(("127.0.0.1", port), timeout=5).close()
    finally:
        sim.close()


STATUS = "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12100 | RSSI: -55"


class PtyEspb:
    """An ESPB on the master side of a real pty, its slave reachable as ``name`` (a symlink, as
    /dev/ttyUSB0 or a by-id name). It answers STATUS with ``reply``; ``asked`` counts the STATUS."""

    def __init__(self, name: Path, reply: str) -> None:
        self.master, self.slave = os.openpty()  # the slave stays open: no EIO before the station
        tty.setraw(self.slave)
        name.unlink(missing_ok=True)
        name.symlink_to(os.ttyname(self.slave))
        self.name = name
        self.reply = reply
        self.asked = 0
        self.alive = True
        self.thread = threading.Thread(target=self._answer, daemon=True)
        self.thread.start()

    def _answer(self) -> None:
        buf = b""
        while self.alive:  # select with a timeout: a read blocked in close() would keep the pty up
            if not select.select([self.master], [], [], 0.02)[0]:
                continue
            buf += os.read(self.master, 256)
            while b"\n" in buf:
                line, buf = buf.split(b"\n", 1)
                if line.strip() == b"STATUS":
                    self.asked += 1
                    os.write(self.master, self.reply.encode()[:-4])  # one burst split mid-line
                    os.write(self.master, self.reply.encode()[-4:])

    def unplug(self) -> None:
        if not self.alive:
            return
        self.alive = False
        self.thread.join()
        os.close(self.master)
        os.close(self.slave)
        self.name.unlink(missing_ok=True)


class LinkWatch:
    """The real SerialLink's callbacks, awaitable."""

    def __init__(self) -> None:
        self.rx: list[str] = []
        self.ups: list[bool] = []
        self.ports: list[str | None] = []
        self._changed = asyncio.Event()

    def on_lines(self, batch: list[tuple[str, str, float]]) -> None:
        self.rx.extend(text for d, text, _ in batch if d == "rx")
        self._changed.set()

    def on_state(self, up: bool, port: str | None) -> None:
        self.ups.append(up)
        self.ports.append(port)
        self._changed.set()

    async def until(self, pred: Any) -> None:
        async with asyncio.timeout(15):
            while not pred():
                self._changed.clear()
                await self._changed.wait()


def _in_own_loop(scenario: Any, tmp_path: Path) -> None:
    """Runs an async scenario on a fresh event loop in its own thread: the browser tests' Playwright
    (sync API) keeps a loop running on the main thread for the rest of the session."""
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        pool.submit(asyncio.run, scenario(tmp_path)).result()


def test_lines_that_arrive_with_the_handshake_reply_are_kept(tmp_path: Path) -> None:
    _in_own_loop(_lines_that_arrive_with_the_handshake_reply_are_kept, tmp_path)


def test_another_espb_under_the_old_name_is_not_taken_while_the_by_id_name_returns(tmp_path: Path) -> None:
    _in_own_loop(_another_espb_under_the_old_name_is_not_taken, tmp_path)


async def _lines_that_arrive_with_the_handshake_reply_are_kept(tmp_path: Path) -> None:
    """A replugged ESPB found by the STATUS handshake: whatever it wrote in the same burst as its
    STATUS reply (a heartbeat, the start of the next line) reaches the station too."""
    name = tmp_path / "ttyUSB0"
    w = LinkWatch()
    finder = PortFinder(str(name), by_id_dir=str(tmp_path / "no-by-id"), scan_globs=())
    link = SerialLink(finder, asyncio.get_running_loop(), w.on_lines, w.on_state, handshake_timeout_s=2.0)
    burst = f"{STATUS}\r\nFLOAT_IDLE\r\n# the next line\r\n"
    espb = PtyEspb(name, burst)
    link.start()
    try:
        await w.until(lambda: w.ups == [True])
        espb.unplug()
        await w.until(lambda: w.ups == [True, False])
        espb = PtyEspb(name, burst)  # back under the same name: not trusted blindly, asked STATUS first
        await w.until(lambda: w.ups == [True, False, True] and "# the next line" in w.rx)
        assert w.rx[-3:] == [STATUS, "FLOAT_IDLE", "# the next line"]
    finally:
        await asyncio.get_running_loop().run_in_executor(None, link.stop)
        espb.unplug()


async def _another_espb_under_the_old_name_is_not_taken(tmp_path: Path) -> None:
    """ESPB leaves /dev/ttyUSB0; another device that also answers STATUS like ESPB (a second float's
    bridge) takes that name; ESPB's own by-id name comes back moments later. The station goes back to
    its ESPB, and never even asks the other one."""
    by_id = tmp_path / "by-id"
    by_id.mkdir()
    usb0 = tmp_path / "ttyUSB0"
    w = LinkWatch()
    mine = PtyEspb(usb0, f"{STATUS}\r\n")
    stable = by_id / "usb-Silicon_Labs_CP2102_ESPB_0001-if00-port0"
    stable.symlink_to(os.path.realpath(usb0))
    finder = PortFinder(str(usb0), by_id_dir=str(by_id), scan_globs=())
    link = SerialLink(finder, asyncio.get_running_loop(), w.on_lines, w.on_state, handshake_timeout_s=2.0)
    link.start()
    other = None
    try:
        await w.until(lambda: w.ups == [True])
        mine.unplug()
        stable.unlink()
        await w.until(lambda: w.ups == [True, False])
        other = PtyEspb(usb0, "CONNECTED_W_DATA | AUTO_MODE_YES | CONN_OK | BATTERY: 11900 | RSSI: -70\r\n")
        await asyncio.sleep(1.0)  # the station retries every 0.2-0.4 s: it has looked at ttyUSB0 by now
        back = PtyEspb(tmp_path / "ttyUSB1", f"{STATUS}\r\n")
        stable.symlink_to(os.path.realpath(back.name))
        await w.until(lambda: w.ups == [True, False, True])
        assert w.ports[-1] == str(stable)
        assert other.asked == 0, "the other device was asked STATUS: it could have been taken for ESPB"
        back.unplug()
    finally:
        await asyncio.get_running_loop().run_in_executor(None, link.stop)
        for espb in (mine, other):
            if espb is not None:
                espb.unplug()
