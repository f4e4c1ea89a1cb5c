"""One Settings object for the station; the CLI fills it from flags and environment variables."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]


def _default_sim_binary() -> Path:
    return Path(os.environ.get("FLOAT_SIM") or REPO_ROOT / "build" / "float-sim")


def _default_db() -> Path:
    return Path(os.environ.get("FLOAT_STATION_DB") or REPO_ROOT / "var" / "station.sqlite3")


@dataclass
class Settings:
    # ESPB: a device path or pyserial URL (socket://host:port); None starts the embedded float-sim.
    port: str | None = None
    sim_binary: Path = field(default_factory=_default_sim_binary)
    sim_speed: float = 1.0
    sim_data_dir: Path | None = None  # default: next to the database
    sim_args: tuple[str, ...] = ()
    sim_scenario: str | None = None  # serve --scenario: the float the embedded float-sim runs (its name)
    sim_setup: tuple[str, ...] = ()  # serve --scenario: its run.setup lines, sent once the float is idle
    # serve --float-profile: the team's file, from then on the profile the station expects (profiles/).
    float_profile_file: Path | None = None
    host: str = "127.0.0.1"
    http_port: int = 8000
    db_path: Path = field(default_factory=_default_db)
    web_dir: Path = REPO_ROOT / "web"
    # Command cycle: how long to wait for the acceptance reply before reporting the command failed.
    # ESPA waits up to 1 s for the ACK's delivery and ESPB retries a forward for 100 ms.
    ack_timeout_s: float = 3.0
    status_poll_s: float = 3.0  # the reference GUI polled every 3 s
    status_timeout_s: float = 2.0
    # POST /status/refresh writes STATUS at most this often, whoever asks (refreshes share it).
    status_refresh_min_s: float = 1.0
    download_timeout_s: float = 300.0
    # A download attempt not delivered (radio drop) is retried after about this long (jittered).
    download_retry_s: float = 1.0
    # Attempts in a row that bring no new record before a download gives up.
    download_attempts: int = 8
    # The post-recovery transmission without asking: once a mission's float is back idle with data,
    # the station downloads it by itself (auto_download.py; serve --no-auto-download, the dashboard).
    auto_download: bool = True
    # UTC by default: TIME_SYNC (this computer's clock) when the float is first found idle after a
    # (re)connect and again right before GO, so the pre-descent packet and every record carry UTC.
    time_sync: bool = True
    serial_by_id_dir: str = "/dev/serial/by-id"
    serial_scan_globs: tuple[str, ...] = ("/dev/ttyUSB*", "/dev/ttyACM*")
    serial_handshake_s: float = 2.0  # how long a candidate port gets to answer STATUS like ESPB
    journal_flush_s: float = 0.25
    # Security (see access.py): the token that lets other computers command; origins allowed by CORS.
    control_token: str | None = field(default_factory=lambda: os.environ.get("FLOAT_STATION_TOKEN") or None)
    cors_origins: tuple[str, ...] = ()
    # Names (besides loopback and --host) browsers may use for the station, e.g. "deck-laptop.local".
    allowed_hosts: tuple[str, ...] = ()
    # Limits (docs/security.md): request bodies, WebSocket clients per address and in all.
    max_body_bytes: int = 64 * 1024
    ws_per_client: int = 16
    ws_total: int = 256
    # Events queued for one WebSocket client before it counts as too slow and is dropped (it reconnects
    # and gets a fresh snapshot).
    ws_queue_events: int = 5000
    # Requests one other computer without the token may have in flight (a browser opens 6 connections).
    requests_per_client: int = 8
    # Requests all other computers without the token may have in flight together.
    watcher_requests_total: int = 48
    # Journal rows per page for watch-only clients (the operator may ask up to 5000).
    watcher_journal_rows: int = 500

    @property
    def embedded_sim(self) -> bool:
        return self.port is None
