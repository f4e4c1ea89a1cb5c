"""`float-station`: serve (the default) and script-friendly subcommands against a running station."""

from __future__ import annotations

import argparse
import faulthandler
import json
import logging
import os
import re
import signal
import sys
from importlib import metadata
from pathlib import Path
from typing import Any

from .fit import cli as fit_cli
from .profiles import cli as profile_cli
from .settings import Settings

DEFAULT_URL = os.environ.get("FLOAT_STATION_URL", "http://127.0.0.1:8000")
DEFAULT_HTTP_PORT = 8000


EXAMPLES = """\
examples:
  float-station                                  station on the embedded float-sim, http://127.0.0.1:8000
  float-station --serial /dev/ttyUSB0            a real ESPB on USB
  float-station --serial /dev/serial/by-id/usb-Silicon_Labs_CP2102-if00-port0
  float-station --serial socket://192.168.4.2:5000 --port 8080   an ESPB bridged over TCP, HTTP on 8080
  float-station --host 0.0.0.0 --token "$TOKEN"  serve the deck LAN; other computers command with the token
  float-station --sim-speed 20                   a faster simulated float for demos
  float-station send GO                          (against a running station; --url or FLOAT_STATION_URL)
  float-station send SYRINGE_SET u=0.5 dur_s=10
  float-station status --refresh
  float-station wait                             until the float is idle (homed, or back after GO)
  float-station download && float-station export 1 -o mission-1.csv
"""


def _version() -> str:
    try:
        return metadata.version("float-station")
    except metadata.PackageNotFoundError:  # run from a source tree that was never installed
        return "unknown"


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="float-station",
        description=__doc__,
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("--version", action="version", version=f"float-station {_version()}")
    sub = ap.add_subparsers(dest="cmd")

    serve = sub.add_parser(
        "serve",
        help="run the station (embedded float-sim unless --serial is given)",
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    _serve_args(serve)
    _serve_args(ap)  # `float-station` alone = `float-station serve`

    def client(name: str, help_: str) -> argparse.ArgumentParser:
        p = sub.add_parser(name, help=help_)
        p.add_argument("--url", default=DEFAULT_URL, help=f"station base URL (default {DEFAULT_URL})")
        return p

    send = client("send", "send a command, e.g. `send GO` or `send SYRINGE_SET u=0.5 dur_s=10`")
    send.add_argument("name")
    send.add_argument("params", nargs="*", metavar="NAME=VALUE")
    send.add_argument(
        "--force-profile",
        action="store_true",
        help="GO: fly even though the float's profile is not the one the station expects",
    )
    send.add_argument(
        "--force-company",
        action="store_true",
        help="GO: fly although the float's company number is the placeholder EX01 (a rehearsal)",
    )
    st = client("status", "print the station status")
    st.add_argument("--refresh", action="store_true", help="ask ESPB for a fresh STATUS first")
    dl = client("download", "send LISTENING and wait until the mission is stored")
    dl.add_argument("--timeout", type=float, default=300.0)
    wt = client("wait", "wait until the float is idle at the surface (homed after power-up, back after GO)")
    wt.add_argument("--timeout", type=float, default=900.0, help="seconds (default 900: a whole mission)")
    client("missions", "list stored missions")
    ex = client(
        "export",
        "write a mission as the float's CSV (default), JSON, the spreadsheet CSV (sheet), its judge packets"
        " only (judge) or the sheet's metadata (meta); docs/judges-and-csv.md",
    )
    ex.add_argument("id", type=_mission_ref, help="a mission id, or `last` (the latest stored)")
    ex.add_argument("--format", choices=tuple(EXPORTS), default="csv")
    ex.add_argument("-o", "--output", type=Path, help="file to write (default: stdout)")
    fit_cli.add_parsers(sub, client)
    profile_cli.add_parsers(sub, client)
    return ap


# `export --format` and the route suffix of each.
EXPORTS = {"csv": ".csv", "json": ".json", "sheet": ".sheet.csv", "judge": ".judge.csv", "meta": ".meta.json"}


def _serve_args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--serial",
        metavar="PATH",
        help="ESPB's serial port: /dev/ttyUSB0, /dev/serial/by-id/..., socket://host:port "
        "(default: start the embedded float-sim)",
    )
    p.add_argument(
        "--port",
        metavar="N",
        help=f"HTTP port to serve on (default {DEFAULT_HTTP_PORT}); a path or URL here is the old "
        "spelling of --serial, accepted with a warning until the next release",
    )
    p.add_argument("--http-port", type=int, help="deprecated: use --port")
    p.add_argument(
        "--sim-binary", type=Path, help="float-sim to start when no --serial (default build/float-sim)"
    )
    p.add_argument("--sim-speed", type=float, default=1.0, help="run the embedded float-sim N x faster")
    p.add_argument(
        "--scenario", type=Path, help="the embedded float-sim flies this float-sim scenario (e.g. a fit's)"
    )
    p.add_argument(
        "--sim-data-dir", type=Path, help="float-sim's flash and NVS (default: var/sim next to the db)"
    )
    p.add_argument(
        "--host",
        default="127.0.0.1",
        help="address to serve on (default loopback only); other hosts need --token for remote commands",
    )
    p.add_argument(
        "--token",
        help="control token other computers must send to command; prefer the environment variable "
        "FLOAT_STATION_TOKEN (a flag is visible to every user in the process list)",
    )
    p.add_argument(
        "--allow-host",
        action="append",
        default=[],
        metavar="NAME",
        help="a name browsers may use for this station besides loopback and --host, e.g. "
        "deck-laptop.local (repeatable; other names are refused: DNS rebinding)",
    )
    p.add_argument(
        "--cors-origin",
        action="append",
        default=[],
        help="an origin allowed to call the API from a browser (repeatable; default none)",
    )
    p.add_argument(
        "--db", type=Path, help="SQLite database (default var/station.sqlite3, env FLOAT_STATION_DB)"
    )
    p.add_argument("--ack-timeout", type=float, default=3.0, help="seconds to wait for a command's ACK")
    p.add_argument("--status-poll", type=float, default=3.0, help="STATUS poll period in seconds")
    p.add_argument(
        "--no-time-sync",
        dest="time_sync",
        action="store_false",
        help="do not set the float's clock to UTC (TIME_SYNC) after a (re)connect and before GO",
    )
    p.add_argument(
        "--no-auto-download",
        dest="auto_download",
        action="store_false",
        help="do not download a mission's data by itself once the float is back with it (the dashboard "
        "can switch it on again)",
    )
    p.add_argument(
        "--float-profile",
        type=Path,
        metavar="FILE",
        help="the team's float-profile file: the profile the station expects the float to fly (kept in "
        "the data dir; GO is refused while the float's profile differs, unless forced)",
    )
    p.add_argument("--log-level", default="info")


def _mission_ref(value: str) -> int | str:
    if value == "last":
        return value
    try:
        return int(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{value!r}: a mission id (an integer) or `last`") from None


class UsageError(Exception):
    """A serve flag that cannot be honoured; the message says what is valid."""


def serial_and_http_port(args: argparse.Namespace) -> tuple[str | None, int, list[str]]:
    """ESPB's serial port, the HTTP port and deprecation warnings, from --serial/--port/--http-port.

    Until the next release the old spellings still work: `--port` whose value is not a decimal
    integer (a path such as /dev/ttyUSB0, COM3 or a socket:// URL) is the serial device, and
    `--http-port N` is `--port N`. Each says so on stderr."""
    warnings: list[str] = []
    serial: str | None = args.serial
    http_port: int | None = None
    if args.port is not None:
        value = args.port.strip()
        if re.fullmatch(r"[+-]?[0-9]+", value):
            http_port = int(value)
        else:
            if serial is not None:
                raise UsageError(
                    f"--port {value} is a serial device and --serial {serial} is another: "
                    "give the device once, with --serial PATH (--port is the HTTP port)"
                )
            serial = value
            warnings.append(
                f"--port {value} as the serial device is deprecated: use --serial {value} "
                "(--port now takes the HTTP port, like other web servers)"
            )
    if args.http_port is not None:
        if http_port is not None and http_port != args.http_port:
            raise UsageError(
                f"--port {http_port} and --http-port {args.http_port} disagree: give the HTTP port once, "
                "with --port N"
            )
        http_port = args.http_port
        warnings.append(f"--http-port is deprecated: use --port {args.http_port}")
    if http_port is None:
        http_port = DEFAULT_HTTP_PORT
    if not 1 <= http_port <= 65535:
        raise UsageError(f"HTTP port {http_port} is out of range: expected 1..65535")
    if serial is not None and not serial.strip():
        raise UsageError("--serial needs a device path or URL, e.g. /dev/ttyUSB0 or socket://host:port")
    return serial, http_port, warnings


def settings_from_args(args: argparse.Namespace) -> Settings:
    """The serve flags as Settings; deprecated spellings are warned about on stderr."""
    serial, http_port, warnings = serial_and_http_port(args)
    for w in warnings:
        print(f"float-station: warning: {w}", file=sys.stderr, flush=True)
    settings = Settings(
        port=serial,
        sim_speed=args.sim_speed,
        host=args.host,
        http_port=http_port,
        ack_timeout_s=args.ack_timeout,
        status_poll_s=args.status_poll,
    )
    if args.token:
        settings.control_token = args.token
    settings.cors_origins = tuple(args.cors_origin)
    settings.allowed_hosts = tuple(args.allow_host)
    settings.time_sync = args.time_sync
    settings.auto_download = args.auto_download
    if args.sim_binary:
        settings.sim_binary = args.sim_binary
    if args.db:
        settings.db_path = args.db
    if args.sim_data_dir:
        settings.sim_data_dir = args.sim_data_dir
    if args.float_profile is not None:
        settings.float_profile_file = _float_profile(args.float_profile)
    if args.scenario is not None:
        settings.sim_args = (*settings.sim_args, "--scenario", str(args.scenario))
        settings.sim_scenario = _scenario_name(args.scenario, serial)
        settings.sim_setup = _scenario_setup(args.scenario)
    return settings


def _float_profile(path: Path) -> Path:
    """A profile file the station could not read is refused now, with the reason."""
    from .profiles.document import parse
    from .profiles.schema import ProfileError

    try:
        parse(path.read_bytes())
    except (OSError, ProfileError) as exc:
        raise UsageError(f"--float-profile {path}: {exc}") from exc
    return path


def _scenario_name(path: Path, serial: str | None) -> str:
    """The scenario's name (shown on the dashboard); a file float-sim could not load is refused now."""
    if serial is not None:
        raise UsageError("--scenario runs the embedded float-sim: it cannot go with --serial (a real ESPB)")
    try:
        doc = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise UsageError(f"--scenario {path}: not a readable JSON scenario ({exc})") from exc
    if not isinstance(doc, dict):
        raise UsageError(f"--scenario {path}: a scenario is a JSON object (see firmware/sim/scenarios/)")
    return str(doc.get("name") or path.stem)


def _scenario_setup(path: Path) -> tuple[str, ...]:
    """The scenario's run.setup lines, each checked against the command table now (scenario_setup.py)."""
    from .scenario_setup import SetupError, settings_lines

    run = json.loads(path.read_text()).get("run") or {}
    setup = run.get("setup") or [] if isinstance(run, dict) else None
    if not isinstance(setup, list):
        raise UsageError(f"--scenario {path}: run.setup must be a list of command lines")
    try:
        settings_lines(setup)
    except SetupError as exc:
        raise UsageError(f"--scenario {path}: run.setup: {exc}") from exc
    return tuple(setup)


def serve(args: argparse.Namespace) -> int:
    import uvicorn

    from .access import is_loopback, token_problem
    from .app import create_app
    from .serving import raise_open_file_limit, server_config
    from .sim_process import SimProcess

    try:
        settings = settings_from_args(args)
    except UsageError as exc:
        print(f"float-station: {exc}", file=sys.stderr)
        return 2
    problem = token_problem(settings.control_token)
    if problem is not None:
        print(f"float-station: {problem}", file=sys.stderr)
        return 2
    if settings.embedded_sim:
        probe = SimProcess(settings.sim_binary)
        if not probe.binary.is_file():
            print(
                f"float-station: float-sim not found at {probe.binary}; run `make build` first "
                "(or --sim-binary PATH / FLOAT_SIM=PATH), or --serial PATH for a real ESPB",
                file=sys.stderr,
            )
            return 2
    logging.basicConfig(level=args.log_level.upper(), format="%(asctime)s %(name)s %(levelname)s %(message)s")
    where = settings.port or f"embedded float-sim ({settings.sim_binary}, speed {settings.sim_speed:g}x)"
    print(f"Float Station on http://{settings.host}:{settings.http_port}  ESPB: {where}", flush=True)
    if not is_loopback(settings.host) and not settings.control_token:
        print(
            "float-station: serving the network without a control token: other computers can watch, "
            "not command (set --token or FLOAT_STATION_TOKEN to allow them)",
            file=sys.stderr,
            flush=True,
        )
    raise_open_file_limit()  # 1 024 open files is a few hundred idle sockets from the LAN
    faulthandler.register(signal.SIGUSR1)  # `kill -USR1 <pid>`: every thread's stack, for a hung station
    uvicorn.Server(server_config(create_app(settings), settings, log_level=args.log_level)).run()
    return 0


def _request(method: str, url: str, **kw: Any) -> Any:
    import httpx

    token = os.environ.get("FLOAT_STATION_TOKEN")  # a station serving the LAN wants it for commands
    if token:
        kw["headers"] = {**kw.get("headers", {}), "Authorization": f"Bearer {token}"}
    try:
        r = httpx.request(method, url, timeout=kw.pop("timeout", 30.0), **kw)
    except httpx.HTTPError as exc:
        raise SystemExit(f"float-station: cannot reach the station at {url}: {exc}") from exc
    if r.status_code >= 400:
        try:
            detail = r.json().get("detail", r.text)
        except ValueError:
            detail = r.text
        raise SystemExit(f"float-station: HTTP {r.status_code}: {detail}")
    return r


def client(args: argparse.Namespace) -> int:
    base = args.url.rstrip("/") + "/api/v1"
    if args.cmd == "send":
        params = {}
        for item in args.params:
            key, sep, value = item.partition("=")
            if not sep:
                raise SystemExit(f"float-station: parameter {item!r} must be NAME=VALUE")
            params[key] = value  # as typed: the station converts by the table and names a bad one
        forced = {"force_profile": args.force_profile, "force_company": args.force_company}
        query = {k: "true" for k, v in forced.items() if v} or None
        r = _request("POST", f"{base}/commands/{args.name}", json={"params": params}, params=query)
        body = r.json()
        print(f"{body['command']}: {body['ack']} ({body['elapsed_ms']} ms)")
    elif args.cmd == "status":
        r = _request("POST", f"{base}/status/refresh") if args.refresh else _request("GET", f"{base}/status")
        print(json.dumps(r.json(), indent=2))
    elif args.cmd == "download":
        from .download_progress import run_with_progress

        r = run_with_progress(
            lambda: _request(
                "POST",
                f"{base}/missions/download",
                params={"timeout_s": args.timeout},
                timeout=args.timeout + 10,
            ),
            lambda: _request("GET", f"{base}/status", timeout=5.0).json(),
            lambda r: int(r.json()["record_count"]),
        )
        m = r.json()
        verdict = "PASS" if m.get("mate_pass") else "FAIL"
        print(
            f"mission {m['id']}: {m['record_count']} records, MATE {verdict}"
            + (" (already stored)" if m.get("duplicate") else "")
            + (" - HIL: simulated depth, not a wet run" if m.get("hil") else "")
        )
    elif args.cmd == "wait":
        from .cli_wait import wait

        return wait(lambda: _request("GET", f"{base}/status", timeout=10.0).json(), args.timeout)
    elif args.cmd == "missions":
        for m in _request("GET", f"{base}/missions").json():
            # Each by its kind's own standard: a fit test plan is "plan flown", never a MATE FAIL.
            judged = m.get("judged") or {}
            verdict = "MATE " + ("PASS" if m.get("mate_pass") else "FAIL")
            if judged.get("standard") == "fit test plan":
                verdict = f"fit test plan: {judged.get('summary')}"
            done = "complete" if m["complete"] else "incomplete"
            hil = "\tHIL (simulated depth)" if m.get("hil") else ""
            kind = f"\t{m.get('kind_label') or 'mission'}\tGO {m.get('go_at_utc') or 'not known'}"
            print(f"{m['id']}\t{m['record_count']} records\t{done}\t{verdict}{hil}{kind}")
    elif args.cmd == "export":
        if args.id == "last":
            stored = _request("GET", f"{base}/missions").json()  # oldest first
            if not stored:
                raise SystemExit("float-station: no mission stored yet: `float-station download` first")
            args.id = stored[-1]["id"]
        r = _request("GET", f"{base}/missions/{args.id}{EXPORTS[args.format]}")
        if args.output:
            args.output.write_bytes(r.content)
            if args.format == "csv" and "link" in r.headers:
                # The CSV keeps the spec's columns; its float profile is the sidecar beside it.
                side = args.output.with_suffix(".profile.json")
                side.write_bytes(_request("GET", f"{base}/missions/{args.id}.profile.json").content)
                print(f"float profile of mission {args.id}: {side}", file=sys.stderr)
        else:
            sys.stdout.buffer.write(r.content)
    return 0


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if args.cmd in (None, "serve"):
        return serve(args)
    if args.cmd in fit_cli.COMMANDS:
        return fit_cli.run(args)
    if args.cmd in profile_cli.COMMANDS:
        return profile_cli.run(args, _request)
    return client(args)


if __name__ == "__main__":
    raise SystemExit(main())
