"""A scripted ESPB on a real TCP socket (what pyserial opens as socket://), for command-cycle rule
tests. It speaks ESPB's USB grammar: STATUS answered locally, commands answered with the ACK strings,
then an idle line when the scripted execution ends; LISTENING replays records then STOP_DATA."""

from __future__ import annotations

import contextlib
import json
import queue
import socket
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from float_station.protocol import COMMANDS_BY_NAME
from float_station.testing import socket_lines

LIVE_PACKET = (
    '{"company_number":"EX01","time_s":12.00,"pressure_kpa":101.30,"depth_m":-0.01,"phase":"live",'
    '"sensor_depth_m":0.00}'
)


@dataclass
class Behaviour:
    ack: str | None = "default"  # "default": the table's ACK; None: never answer
    ack_delay_s: float = 0.0
    exec_s: float = 0.1
    idle: str | None = "FLOAT_IDLE"  # None: never report idle
    lines: list[str] = field(default_factory=list)  # sent after the ACK (data, logs)


class FakeEspb:
    def __init__(self, port: int = 0) -> None:
        self.state = "CONNECTED"
        self.auto_mode = False
        self.conn = "CONN_OK"
        self.battery_mv = 12450
        self.rssi = -63
        self.contract: str | None = None  # " | CONTRACT <this>" at the end of STATUS (None: an older ESPB)
        self.answer_status = True
        self.behaviour: dict[str, Behaviour] = {}
        self.next_behaviours: dict[str, list[Behaviour]] = {}  # used once each, before ``behaviour``
        self.records: list[str] = []
        self.announce_total = False  # like a float that starts each replay with DATA_TOTAL
        self.received: list[str] = []
        self._cond = threading.Condition()
        self._client: socket.socket | None = None
        self._send_lock = threading.Lock()
        self._actions: queue.Queue[tuple[float, list[str], str | None] | None] = queue.Queue()
        self._stop = threading.Event()
        self._listener: socket.socket | None = None
        self.port = port
        self._listen()
        threading.Thread(target=self._act, daemon=True).start()

    @property
    def url(self) -> str:
        return f"socket://127.0.0.1:{self.port}"

    def _listen(self) -> None:
        s = socket.socket()
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        s.bind(("127.0.0.1", self.port))
        s.listen(1)
        self.port = s.getsockname()[1]
        self._listener = s
        threading.Thread(target=self._accept, args=(s,), daemon=True).start()

    def _accept(self, listener: socket.socket) -> None:
        while not self._stop.is_set():
            try:
                client, _ = listener.accept()
            except OSError:
                return
            client.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            self._client = client
            self._serve(client)

    def _serve(self, client: socket.socket) -> None:
        for raw in socket_lines(client):
            self._on_line(raw.decode().rstrip("\r"))

    # ---- ESPB behaviour ---------------------------------------------------------------------------

    def status_line(self) -> str:
        am = "AUTO_MODE_YES" if self.auto_mode else "AUTO_MODE_NO"
        line = f"{self.state} | {am} | {self.conn} | BATTERY: {self.battery_mv} | RSSI: {self.rssi}"
        return line + (f" | CONTRACT {self.contract}" if self.contract else "")

    def _on_line(self, line: str) -> None:
        with self._cond:
            self.received.append(line)
            self._cond.notify_all()
        name = line.split(" ", 1)[0]
        if name == "STATUS":
            if self.answer_status:
                self.send(self.status_line())
            return
        spec = COMMANDS_BY_NAME.get(name)
        if spec is None:
            self.send(f"ERR bad_line - unknown command {name}")
            return
        queued = self.next_behaviours.get(name)
        b = queued.pop(0) if queued else self.behaviour.get(name, Behaviour())
        if b.ack is None:
            return
        ack = b.ack
        lines = list(b.lines)
        if ack == "default":
            if name == "LISTENING":
                ack, lines = "", [*self._total(self.records), *self.records, "STOP_DATA", *lines]
            elif name == "LISTENING_FROM":  # like ESPA: only the records with seq >= from_seq
                from_seq = int(line.split()[1])
                sent = [r for r in self.records if json.loads(r).get("seq", 0) >= from_seq]
                ack, lines = "", [*self._total(sent), *sent, "STOP_DATA", *b.lines]
            elif name == "SEND_PACKAGE":
                ack = LIVE_PACKET
            elif name == "CONFIG_GET":  # a float with the default profile (profile_float.py keeps one)
                from profile_float import config_lines  # noqa: PLC0415 - it builds on this module

                ack, lines = spec.ack, lines or config_lines()
            else:
                ack = spec.ack
        first = [ack] if ack else []
        self._actions.put((b.ack_delay_s, first + lines, "EXECUTING_CMD" if ack or lines else None))
        if b.idle is not None:
            self._actions.put(
                (b.exec_s, [b.idle], "CONNECTED_W_DATA" if b.idle.endswith("W_DATA") else "CONNECTED")
            )

    def _total(self, records: list[str]) -> list[str]:
        if not self.announce_total:
            return []
        return [f"DATA_TOTAL {len(records)} {sum(len(r) + 2 for r in records)}"]

    def _act(self) -> None:
        while True:
            item = self._actions.get()
            if item is None:
                return
            delay, lines, state = item
            if delay:
                time.sleep(delay)
            if state is not None:
                self.state = state
            for line in lines:
                self.send(line)

    def abort_next_replay_at(self, packet: int) -> None:
        """The next LISTENING replays the records before ``packet``, then ends as ESPA's does when the
        radio drops one (the data kept on the float, FLOAT_IDLE_W_DATA)."""
        aborted = Behaviour(
            ack="",
            lines=[
                *self.records[:packet],
                f"# LISTENING aborted: packet {packet} not delivered; data kept, send LISTENING again",
            ],
            idle="FLOAT_IDLE_W_DATA",
        )
        self.next_behaviours["LISTENING"] = [aborted]

    def send(self, line: str) -> None:
        c = self._client
        if c is None:
            return
        with self._send_lock, contextlib.suppress(OSError):
            c.sendall(line.encode() + b"\r\n")

    def wait_received(self, pred: Callable[[str], bool], timeout: float = 5.0, start: int = 0) -> str:
        deadline = time.monotonic() + timeout
        with self._cond:
            i = start
            while True:
                while i < len(self.received):
                    if pred(self.received[i]):
                        return self.received[i]
                    i += 1
                left = deadline - time.monotonic()
                if left <= 0:
                    raise AssertionError(f"ESPB never received a matching line; got {self.received[-20:]}")
                self._cond.wait(left)

    def go_away(self) -> None:
        """Unplug: close the connection and stop listening."""
        if self._listener is not None:
            self._listener.close()
            self._listener = None
        c, self._client = self._client, None
        if c is not None:
            with contextlib.suppress(OSError):  # already closed by the station
                c.shutdown(socket.SHUT_RDWR)
            c.close()

    def come_back(self) -> None:
        self._listen()

    def close(self) -> None:
        self._stop.set()
        self.go_away()
        self._actions.put(None)
