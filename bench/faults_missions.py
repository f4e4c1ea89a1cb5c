"""The fault matrix's mission rows: headless `float-sim run --go` missions with a fault from the
schedule (ESPA reset mid mission, serial port closed / link dropped during the download, stuck pressure,
battery sag), ESPA's safe states (each with its documented safe action and the event phases its log
shows) and ESPA resets at random moments. Records lost = replayable flash rows whose seq the downloader
never received. Columns: bench/faults.py.
"""

from __future__ import annotations

import csv
import random
import tempfile
from pathlib import Path

from faults_sim import COMMIT_RE, CUT_EMPTY_RE, headless

from float_station.testing import FLASH_CSV, flash_seqs


def replays_asked_again(log: list[str]) -> int:
    """Replays the float ran whose first packet was lost (nothing reached the station), followed by another
    replay: the station could not tell them from undelivered commands and asked again (read-only)."""
    n = 0
    cut_empty = False
    for line in log:
        m = COMMIT_RE.match(line)
        if m and m.group(2) in ("LISTENING", "LISTENING_FROM"):
            n += cut_empty
            cut_empty = False
        elif CUT_EMPTY_RE.search(line):
            cut_empty = True
    return n


# Event phases in the log that say how the float answered a fault (firmware's safe actions).
SAFE_PHASES = ("resumed_after_reset", "fault:", "fault_cleared:", "safe_park")


def flash_events(data_dir: Path) -> list[str]:
    """The phases of the flash log's event rows that tell a fault's story, in log order."""
    path = data_dir / FLASH_CSV
    if not path.exists():
        return []
    with path.open(newline="") as f:
        rows = [r for r in csv.DictReader(f) if r.get("kind") == "event"]
    return [r["phase"] for r in rows if r.get("phase", "").startswith(SAFE_PHASES)]


def mission_row(
    name: str,
    sets: list[str],
    fault: str | list[str],
    seed: int | None,
    safe_action: str | None = None,
) -> dict:
    """A headless mission with `fault` (one spec or several); times like `@download` are placed by a
    fault-free first pass of the same seed."""
    with tempfile.TemporaryDirectory(prefix="faults-") as d0:
        base, base_log = headless(sets, [], seed, d0)
    specs = [place(f, base, base_log) for f in ([fault] if isinstance(fault, str) else fault)]
    with tempfile.TemporaryDirectory(prefix="faults-") as d:
        rep, log = headless(sets, specs, seed, d)
        have = flash_seqs(Path(d), previous=True)
        events = flash_events(Path(d))
    commits: dict[int, int] = {}
    for line in log:
        m = COMMIT_RE.match(line)
        if m:
            commits[int(m.group(3))] = commits.get(int(m.group(3)), 0) + 1
    p = rep["packets"]
    ev = rep["events"]
    done = ev.get("download_done_s")
    base_done = base["events"].get("download_done_s")
    row = {
        "fault": name,
        "commands": sum(commits.values()),
        "committed_once": sum(1 for n in commits.values() if n == 1),
        "duplicates": sum(1 for n in commits.values() if n >= 2),
        "data_reruns": replays_asked_again(log),
        "lost_commands": 1 if ev.get("gave_up") else 0,
        "records_lost": max(0, len(have) - p["downloaded"]),
        "records": p["downloaded"],
        "record_duplicates_dropped": p["duplicates"],
        "download_complete": bool(p["stop_data"]),
        "fault_spec": " ".join(specs),
        "espa_boots": ev.get("espa_boots"),
        "mate_pass": rep["verdict"]["pass"],
        "ice_contacts": len(rep["ice_contacts"]),
        # the time the fault cost: complete download, against the same seed without the fault
        "recovery_s": round(max(0.0, done - base_done), 2) if done and base_done else None,
    }
    if safe_action is not None:
        row["safe_action"] = safe_action
    if events:
        row["notes"] = events
    return row


def place(fault: str, base: dict, base_log: list[str]) -> str:
    """A fault spec with its symbolic time (@listening, @download, @mission) made absolute."""
    ev = base["events"]
    if "@listening" in fault:
        # Between ESPB sending LISTENING and ESPA's next tick (5 ms later): the command gets through,
        # ESPA commits it on receipt, and the replay's first packet meets the drop.
        t = next(float(m.group(1)) for m in map(COMMIT_RE.match, base_log) if m and m.group(2) == "LISTENING")
        return fault.replace("@listening", f"@{t - 0.002:.3f}")
    if "@download" in fault:
        start, end = ev["back_with_data_s"], ev["download_done_s"]
        return fault.replace("@download", f"@{start + 0.4 * (end - start):.2f}")
    if "@mission" in fault:
        start = ev["mission_start_s"]
        return fault.replace("@mission", f"@{start + 0.35 * base['mission_time_s']:.2f}")
    return fault


def random_resets_row(runs: int) -> dict:
    """ESPA reset at a random moment of the mission, `runs` times (seed 100+i, reset uniform in 40..260 s):
    how many runs still pass the MATE rules, and how many broke the surface or touched the ice."""
    rng = random.Random(7)
    sets = ["run.go_at_s=25", "run.max_sim_s=900"]
    totals = {"duplicates": 0, "lost_commands": 0, "records_lost": 0, "ice_contacts": 0, "records": 0}
    mate_pass = surface_broken = complete = 0
    worst_s = 0.0
    for i in range(runs):
        at = rng.uniform(40.0, 260.0)
        with tempfile.TemporaryDirectory(prefix="faults-") as d:
            rep, log = headless(sets, [f"espa_reset@{at:.2f}"], 100 + i, d)
            have = flash_seqs(Path(d), previous=True)
        seqs: dict[int, int] = {}
        for m in filter(None, map(COMMIT_RE.match, log)):
            seqs[int(m.group(3))] = seqs.get(int(m.group(3)), 0) + 1
        p, ev, verdict = rep["packets"], rep["events"], rep["verdict"]
        totals["duplicates"] += sum(1 for n in seqs.values() if n >= 2)
        totals["lost_commands"] += 1 if ev.get("gave_up") else 0
        totals["records_lost"] += max(0, len(have) - p["downloaded"])
        totals["ice_contacts"] += len(rep["ice_contacts"])
        totals["records"] += p["downloaded"]
        mate_pass += bool(verdict["pass"])
        complete += bool(p["stop_data"])
        reqs = verdict["requirements"].items()
        surface_broken += any(k.endswith("no_surface_or_ice") and not r["pass"] for k, r in reqs)
        if ev.get("download_done_s") and ev.get("back_with_data_s"):
            worst_s = max(worst_s, ev["download_done_s"] - ev["back_with_data_s"])
    return {
        "fault": f"ESPA reset at random moments x{runs}",
        "commands": runs,  # one mission per run
        **totals,
        "mate_pass": mate_pass,
        "surface_broken": surface_broken,
        "download_complete": complete == runs,
        "recovery_s": None,
        "safe_action": "resumes from the TOF and the persisted surface zero; no blind rise",
        "notes": [f"longest download {worst_s:.1f} s", f"{complete}/{runs} downloads complete"],
    }


SAFE_STATE_ROWS: list[tuple[str, list[str], str]] = [
    ("ESPA reset under water, mid-ascent", ["espa_reset@100"], "resumed from the TOF, no homing"),
    ("Bar02 stuck 10 s on the way up", ["pressure_stick@110:10"], "slow sink, control resumed"),
    (
        "Bar02 reads fail 120 s",
        ["pressure_invalid@65:120", "retrieve@325"],
        "safe park on the bottom; ROV retrieval",
    ),
    ("TOF dropout 30 s while moving", ["tof_dropout@45:30"], "logged; moves within the counted stroke"),
    (
        "battery low mid-dive",
        ["battery_sag@55:500:1.0", "retrieve@325"],
        "safe park on the bottom; ROV retrieval",
    ),
]
