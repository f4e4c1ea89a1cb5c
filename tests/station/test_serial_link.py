"""The serial link: reconnect after the peer goes away and returns; a re-enumerated port is found by
its /dev/serial/by-id name or a STATUS handshake (real ptys)."""

from __future__ import annotations

import os
import threading
import tty
from pathlib import Path

from fake_espb import FakeEspb
from harness import WsWatcher, make_settings, of_type, run_station


def test_reconnects_after_the_tcp_peer_goes_away_and_returns(tmp_path: Path, espb: FakeEspb) -> None:
    with run_station(make_settings(tmp_path, espb.url)) as st:
        st.wait_status(lambda b: b["serial"]["connected"])
        ws = WsWatcher(st.ws_url)
        try:
            ws.wait_for(of_type("snapshot"))
            espb.go_away()
            ws.wait_for(of_type("serial", connected=False))
            assert st.http.post("/commands/GO").status_code == 503
            espb.come_back()
            up = ws.wait_for(of_type("serial", connected=True))
            assert up["port"] == espb.url
            espb.wait_received(lambda line: line == "STATUS")  # the handshake on reconnect
            r = st.http.post("/commands/GO")
            assert r.status_code == 200 and r.json()["ack"] == "GO_RECVD"
        finally:
            ws.close()


def test_awaiting_ack_fails_when_the_link_drops(tmp_path: Path, espb: FakeEspb) -> None:
    from fake_espb import Behaviour

    espb.behaviour["HOME_MOTOR"] = Behaviour(ack=None)
    with run_station(make_settings(tmp_path, espb.url, ack_timeout_s=5.0)) as st:
        st.wait_status(lambda b: b["serial"]["connected"])
        result: dict = {}
        t = threading.Thread(target=lambda: result.update(r=st.http.post("/commands/HOME_MOTOR")))
        t.start()
        espb.wait_received(lambda line: line == "HOME_MOTOR")
        espb.go_away()
        t.join(timeout=10)
        assert result["r"].status_code == 503
        assert "serial link to ESPB lost" in result["r"].json()["detail"]


class PtyEspb:
    """ESPB on the slave side of a real pty: answers STATUS with its five-field line."""

    def __init__(
        self,
        status: str | None = "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12100 | RSSI: -55",
        avoid: tuple[str, ...] = (),
    ) -> None:
        # A replugged ESPB appears under a new name, as a USB replug under a new ttyUSB would. The
        # kernel hands out the lowest free pts number, and other programs free and take ptys meanwhile:
        # a pty under an avoided name is held open (so it is not handed out again) and another taken.
        self._spacers: list[tuple[int, int]] = []
        self.master, slave = os.openpty()
        while os.ttyname(slave) in avoid:
            self._spacers.append((self.master, slave))
            self.master, slave = os.openpty()
        tty.setraw(slave)
        self.path = os.ttyname(slave)
        self._slave = slave
        self.status = status
        self.received: list[str] = []
        self._alive = True
        threading.Thread(target=self._run, daemon=True).start()

    def _run(self) -> None:
        buf = b""
        while self._alive:
            try:
                chunk = os.read(self.master, 1024)
            except OSError:
                return
            buf += chunk
            *lines, buf = buf.split(b"\n")
            for raw in lines:
                line = raw.decode().strip()
                self.received.append(line)
                reply = {"STATUS": self.status, "GO": "GO_RECVD"}.get(line) if self.status else None
                if reply:
                    try:
                        os.write(self.master, reply.encode() + b"\r\n")
                    except OSError:
                        return

    def unplug(self) -> None:
        self._alive = False
        os.close(self.master)
        os.close(self._slave)
        for fds in self._spacers:
            for fd in fds:
                os.close(fd)


def test_replugged_espb_is_found_under_a_new_name_by_status_handshake(tmp_path: Path) -> None:
    by_id = tmp_path / "by-id"
    by_id.mkdir()
    first = PtyEspb()
    stable = by_id / "usb-Silicon_Labs_CP2102_ESPB-if00-port0"
    stable.symlink_to(first.path)
    settings = make_settings(
        tmp_path,
        first.path,
        serial_by_id_dir=str(by_id),
        serial_scan_globs=(str(tmp_path / "tty*"),),
    )
    with run_station(settings) as st:
        st.wait_status(lambda b: b["serial"]["connected"] and b["bridge"] is not None)
        ws = WsWatcher(st.ws_url)
        try:
            ws.wait_for(of_type("snapshot"))
            first.unplug()
            stable.unlink()
            ws.wait_for(of_type("serial", connected=False))
            # Replugged: a silent device and ESPB appear under new names; only ESPB answers STATUS.
            silent = PtyEspb(status=None, avoid=(first.path,))
            (tmp_path / "ttyUSB0").symlink_to(silent.path)
            second = PtyEspb(
                status="CONNECTED_W_DATA | AUTO_MODE_NO | CONN_OK | BATTERY: 12200 | RSSI: -50",
                avoid=(first.path,),
            )
            (tmp_path / "ttyUSB1").symlink_to(second.path)
            up = ws.wait_for(of_type("serial", connected=True), timeout=15)
            assert up["port"] == str(tmp_path / "ttyUSB1")
            assert "STATUS" in silent.received  # it was asked, and refused for not answering
            body = st.wait_status(lambda b: b["bridge"]["state"] == "CONNECTED_W_DATA")
            assert body["serial"]["port"] == str(tmp_path / "ttyUSB1")
            r = st.http.post("/commands/GO")
            assert r.status_code == 200, r.text
            # the new port's STATUS replies are in the journal
            journal = [x["text"] for x in st.http.get("/journal", params={"limit": 5000}).json()]
            assert second.status in journal
        finally:
            ws.close()


def test_stable_by_id_name_is_preferred_after_replug(tmp_path: Path) -> None:
    by_id = tmp_path / "by-id"
    by_id.mkdir()
    first = PtyEspb()
    stable = by_id / "usb-ESPB-if00"
    stable.symlink_to(first.path)
    settings = make_settings(tmp_path, first.path, serial_by_id_dir=str(by_id), serial_scan_globs=())
    with run_station(settings) as st:
        st.wait_status(lambda b: b["serial"]["connected"])
        first.unplug()
        stable.unlink()
        st.wait_status(lambda b: not b["serial"]["connected"])
        second = PtyEspb(avoid=(first.path,))
        stable.symlink_to(second.path)  # same by-id name, new /dev/pts/N
        assert second.path != first.path
        body = st.wait_status(lambda b: b["serial"]["connected"], timeout=15)
        assert body["serial"]["port"] == str(stable)
        second.unplug()


def test_a_write_to_an_espb_that_stopped_reading_times_out() -> None:
    """A stuck ESPB (its side of the port never read) must not block a write, and with it the reader
    that journals STOP_RECVD, forever: the write fails within serial_link.WRITE_TIMEOUT_S."""
    import serial as pyserial

    from float_station import serial_link

    master, slave = os.openpty()
    tty.setraw(slave)
    port = serial_link.SerialLink._open(None, os.ttyname(slave))  # type: ignore[arg-type]
    outcome: list[BaseException] = []

    def fill() -> None:
        try:
            for _ in range(10_000):  # far beyond a pty's buffer
                port.write(b"x" * 1024)
        except pyserial.SerialTimeoutException as exc:
            outcome.append(exc)

    t = threading.Thread(target=fill, daemon=True)
    t.start()
    t.join(timeout=15)
    try:
        assert not t.is_alive(), "the write blocked with no timeout"
        assert outcome and "timeout" in str(outcome[0]).lower()
    finally:
        os.close(master)  # unblocks a write stuck without a timeout
        port.close()
        os.close(slave)
