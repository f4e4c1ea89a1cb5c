"""Fault matrix: every command kind and a full mission + download under link loss, bursts and faults.

The matrix's schedule, table and command line; the rows come from beside it: faults_sim.py (float-sim
interactive and headless, through float_station.testing's one launcher), faults_cycle.py (the
command-cycle rows), faults_missions.py (the mission rows) and the PRODUCERS.

Two kinds of rows:

* command-cycle rows drive an interactive float-sim over its TCP serial port (ESPB's USB line) with
  the station's own command cycle (server/float_station/cycle.py): send one line, wait for the decisive
  reply (the ACK, an `ERR` about it, the float busy or not committed), then for its completion;
  an operator-style retry (a new line, hence a new seq) follows a reported failure. Every kind of
  command runs once per tour (the float held at the waterline, as before a deployment), then GO, a
  resumable LISTENING download, CLEAR_SD and TRY_UPLOAD.
* mission rows run the headless `float-sim run --go` with a fault from the schedule (ESPA reset mid
  mission, serial port closed / link dropped during the download, stuck pressure, battery sag), ESPA's
  safe states (reset under water, Bar02 stuck or failing, TOF dropout, low battery; each with its
  documented safe action and the event phases its log shows) and ESPA resets at random moments.
* rows from the other fault benches beside this file (PRODUCERS): USB cable replugs against the real
  station (bench/faults_serial.py) and the station killed with SIGKILL mid-download
  (bench/faults_station.py), tagged with their `bench`.

The ground truth for "executed" is ESPA's own console: FloatApp prints `# commit NAME seq N` whenever it
commits a command (float-sim forwards it on stderr, stamped with the simulated time). Records lost =
replayable flash rows (pre_descent, judge, event) whose seq the downloader never received. The driver's
timeouts run on the simulated clock (see InteractiveSim), so a slow machine changes no outcome.

Columns: commands = lines sent (operator retries included); committed_once = ACKed and executed once;
reported_failed = ERR / busy / not-committed and not executed; duplicates = a seq executed twice (any
command), or a command run again by a retry after a failure report that was wrong; data_reruns = a
read-only data command (LISTENING, LISTENING_FROM, SEND_PACKAGE: committed on receipt, the data is the
reply) that ran but whose first packet was lost, so nothing told the station it had run and it asked
again, as designed (records are deduplicated by seq; the log is marked downloaded only once STOP_DATA is
delivered); lost_commands = left without a final answer, or ACKed but never executed; records_lost =
flash records never received; recovery_s = command rows: the longest time from a command's first failed
attempt to the ACK (or first packet) of the retry that got through; mission rows: the time the fault
added to a complete download (against the same seed without the fault). Mission rows add ice_contacts,
mate_pass (the MATE verdict from ground truth; for the random resets the number of runs that passed),
safe_action (the documented answer to the fault) and surface_broken; serial rows add reconnects (the
station's own count). Table headers: once = committed_once, failed = reported_failed, dups = duplicates,
reruns = data_reruns, lost = lost_commands, rec_lost = records_lost, mate = mate_pass, reconn = reconnects.

    .venv/bin/python bench/faults.py [--quick] [--json bench/out/faults.json] [--speed 40]
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys
import time
from pathlib import Path

from faults_cycle import TOUR, cycle_row
from faults_missions import SAFE_STATE_ROWS, mission_row, random_resets_row
from faults_sim import SIM

__all__ = ["PRODUCERS", "SIM", "TOUR", "matrix", "table"]

ROOT = Path(__file__).resolve().parents[1]

LOSS = [0.0, 0.10, 0.30, 0.50]


def matrix(quick: bool, speed: float) -> list[dict]:
    rows: list[dict] = []
    tours = 1
    losses = [0.0, 0.30] if quick else LOSS
    for i, loss in enumerate(losses):
        rows.append(
            cycle_row(
                f"link loss {int(loss * 100)}%",
                [f"radio.loss_rate={loss}"],
                seed=11 + i,
                speed=speed,
                tours=tours,
                mission=True,
            )
        )
    if not quick:  # the sim's MAC retries hide most loss; without them every frame loss reaches the app
        rows.append(
            cycle_row(
                "loss 50%, no MAC retries",
                ["radio.loss_rate=0.5", "radio.mac_retries=0"],
                seed=19,
                speed=speed,
                tours=tours,
                mission=True,
            )
        )
    bursts = (
        [("bursts 12/min x 1 s", 12, 1.0)]
        if quick
        else [
            ("bursts 12/min x 1 s", 12, 1.0),
            ("bursts 4/min x 5 s", 4, 5.0),
            ("loss 30% + bursts 6/min x 2 s", 6, 2.0),
        ]
    )
    for j, (label, per_min, mean_s) in enumerate(bursts):
        sets = [f"radio.burst_per_min={per_min}", f"radio.burst_mean_s={mean_s}"]
        if label.startswith("loss 30%"):
            sets.append("radio.loss_rate=0.3")
        rows.append(cycle_row(label, sets, seed=31 + j, speed=speed, tours=tours, mission=True))
    # 0.5 s radio drops every 1.5 s from the boot on: the tour, GO and the download run under them, and
    # no replay fits between two (a whole one takes 1.1 s), so only LISTENING_FROM completes the download.
    # A drop that begins just after a replay command got through takes the replay's first packet, its
    # only reply: the float ran it, the station saw silence and asks again. That is counted as
    # data_reruns (read-only, records deduplicated by seq), never as a duplicate; a seq run twice or a
    # non-data command run again by a retry still is.
    drops = [f"link_drop@{5 + 1.5 * k:.1f}:0.5" for k in range(800)]
    rows.append(
        cycle_row(
            "radio drops 0.5 s every 1.5 s",
            [],
            seed=41,
            speed=speed,
            tours=tours,
            mission=True,
            fault_specs=drops,
        )
    )
    headless_rows = [
        ("ESPA reset mid-mission", [], "espa_reset@mission", 51),
        ("serial closed 3 s during download", [], "serial_close@download:3", 52),
        ("link drop 30 s during download", [], "link_drop@download:30", 53),
        # placed by the fault-free pass so that it takes the first packet (deterministic: data_reruns 1)
        ("radio drop as the replay starts", [], "link_drop@listening:0.5", 41),
    ]
    if not quick:
        headless_rows += [
            ("ESPA reset during download", [], "espa_reset@download", 54),
            ("Bar02 stuck 5 s mid-mission", [], "pressure_stick@mission:5", 55),
            ("battery sag 1.5 V mid-mission", [], "battery_sag@mission:30:1.5", 56),
            ("link loss 50% + ESPA reset", ["radio.loss_rate=0.5"], "espa_reset@mission", 57),
        ]
    for label, sets, fault, seed in headless_rows:
        rows.append(mission_row(label, sets, fault, seed=seed))
    # ESPA's safe states (default scenario and seed; the mission starts at ~21 s): each row names the
    # documented safe action and must keep the ice untouched; `notes` = the event phases the log shows.
    for label, faults, action in SAFE_STATE_ROWS:
        rows.append(mission_row(label, [], faults, seed=None, safe_action=action))
    rows.append(random_resets_row(6 if quick else 40))
    rows += producer_rows(quick)
    return rows


# Rows produced by the other fault benches beside this file: (module, function(quick) -> rows).
PRODUCERS = [
    ("faults_serial", "serial_replug_rows"),  # USB cable pulled and plugged back (station reconnects)
    ("faults_station", "station_kill_rows"),  # the station killed with SIGKILL mid-download, restarted
    ("faults_profile", "profile_rows"),  # population floats reset at random moments; profile power cuts
]


def producer_rows(quick: bool) -> list[dict]:
    """The serial and station-process rows, from bench/faults_serial.py and bench/faults_station.py."""
    rows: list[dict] = []
    for module, func in PRODUCERS:
        path = Path(__file__).with_name(f"{module}.py")
        if not path.exists():
            continue  # that bench is not in this tree
        mod = importlib.import_module(module)  # beside this file: on sys.path when run or under pytest
        rows += [{**r, "bench": f"bench/{module}.py"} for r in getattr(mod, func)(quick)]
    return rows


# (row key, header, width)
COLUMNS = [
    ("fault", "fault", 34),
    ("commands", "commands", 8),
    ("committed_once", "once", 5),
    ("reported_failed", "failed", 6),
    ("duplicates", "dups", 4),
    ("data_reruns", "reruns", 6),
    ("lost_commands", "lost", 4),
    ("records", "records", 7),
    ("records_lost", "rec_lost", 8),
    ("recovery_s", "recovery_s", 10),
    ("ice_contacts", "ice", 3),
    ("mate_pass", "mate", 4),
    ("reconnects", "reconn", 6),
]


def cell(v: object) -> str:
    if v is None or v == "":
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    return str(v)


def table(rows: list[dict]) -> str:
    """Fault x outcome, one line per row, then each row's documented safe action (if it has one)."""
    cols = [(c, h, max(w, *(len(r["fault"]) for r in rows)) if c == "fault" else w) for c, h, w in COLUMNS]
    head = " ".join(f"{h:>{w}}" if i else f"{h:<{w}}" for i, (_, h, w) in enumerate(cols))
    out = [head, "-" * len(head)]
    for r in rows:
        cells = [f"{cell(r.get(c)):{'<' if i == 0 else '>'}{w}}" for i, (c, _, w) in enumerate(cols)]
        out.append(" ".join(cells))
    actions = [f"  {r['fault']}: {r['safe_action']}" for r in rows if r.get("safe_action")]
    if actions:
        out += ["", "safe actions:", *actions]
    return "\n".join(out)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer rows (the pytest's subset)")
    ap.add_argument("--speed", type=float, default=40.0, help="interactive float-sim speed factor")
    ap.add_argument("--json", default=str(ROOT / "bench" / "out" / "faults.json"))
    a = ap.parse_args()
    if not SIM.exists():
        print(f"error: {SIM} not found; run `make build` first", file=sys.stderr)
        return 2
    t0 = time.monotonic()
    rows = matrix(a.quick, a.speed)
    print(table(rows))
    print(f"({len(rows)} rows in {time.monotonic() - t0:.1f} s wall)")
    Path(a.json).parent.mkdir(parents=True, exist_ok=True)
    Path(a.json).write_text(json.dumps(rows, indent=1) + "\n")
    print(f"wrote {a.json}")
    bad = [r["fault"] for r in rows if r["duplicates"] or r["records_lost"] or r["lost_commands"]]
    if bad:
        print("rows with duplicates, lost commands or lost records: " + ", ".join(bad))
        return 1  # `make faults` fails: the issue wants every row at 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
