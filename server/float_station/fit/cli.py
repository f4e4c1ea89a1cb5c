"""`float-station fit`, `rehearse` and `fit-plan`: the pool-to-laptop loop from a shell."""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

COMMANDS = ("fit", "rehearse", "fit-plan")


def add_parsers(sub: Any, client: Callable[[str, str], argparse.ArgumentParser]) -> None:
    f = client("fit", "fit float-sim's plant to a mission log: a stored MISSION_ID or a CSV file")
    f.add_argument(
        "source", help="MISSION_ID (fetched from the station) or FILE.csv (DUMP_LOG, export, flash)"
    )
    f.add_argument(
        "-o", "--out", type=Path, default=Path("."), help="directory for the scenario, report, plot"
    )
    # Each one, unless given: the mission's own float profile (a MISSION_ID) or --profile's file, else the
    # contract's default (the default float); the report says where each came from (docs/fit.md).
    f.add_argument(
        "--length", type=float, help="float length top to bottom, m (profile float_length_m; default 0.6)"
    )
    f.add_argument(
        "--diameter", type=float, help="hull outer diameter, m (profile hull_diameter_m; default 0.1)"
    )
    f.add_argument(
        "--syringe-ml",
        type=float,
        help="one syringe's size as on its barrel, mL, two fitted (profile syringe_ml; default 60: the "
        "default float's 2 x 60 mL, whose 35 mm of travel move 38.9 mL)",
    )
    f.add_argument(
        "--stroke-ml",
        type=float,
        help="the volume a full stroke of both syringes moves, mL, if measured (default: from --syringe-ml, "
        "38.9 for 2 x 60 mL)",
    )
    f.add_argument("--water", type=float, help="water density, kg/m^3 (profile water_kg_m3; default 997)")
    f.add_argument("--profile", type=Path, help="for a FILE.csv: the float-profile file the float flew with")
    f.add_argument(
        "--config",
        type=Path,
        help="your float's configuration, one CASCADE_SET line each (stroke_s, float_length_m, ...): put "
        "in the scenario's run.setup before the tuned settings, so rehearse flies your stepper and geometry",
    )
    f.add_argument("--apply", action="store_true", help="send the proposed CASCADE_SET lines to the float")
    f.add_argument("--yes", action="store_true", help="with --apply: do not ask for confirmation")
    r = client("rehearse", "fly the full MATE mission on a scenario (e.g. a fit's) in float-sim, headless")
    r.add_argument("scenario", type=Path)
    r.add_argument("--seed", type=int, default=1)
    p = client(
        "fit-plan", "run the fitting test plan on the float (PROFILE_SET, GO, download) via the station"
    )
    p.add_argument("--timeout", type=float, default=600.0)


def run(args: argparse.Namespace) -> int:
    from ..fit.log import FitDataError
    from ..fit.plant import FitSetupError
    from ..fit.simrun import SimRunError

    try:
        if args.cmd == "fit":
            return _fit(args)
        if args.cmd == "rehearse":
            return _rehearse(args)
        return _plan(args)
    except (FitDataError, FitSetupError, SimRunError, OSError, ValueError) as exc:
        print(f"float-station {args.cmd}: {exc}", file=sys.stderr)
        return 2


def _fit(args: argparse.Namespace) -> int:
    import httpx

    from ..cli import _request
    from ..fit import geometry, model, report
    from ..fit import log as fitlog
    from ..fit.tune import command_lines, proposal

    base = args.url.rstrip("/") + "/api/v1"
    profile: dict[str, Any] | None = None
    where = "default"
    rows: list[dict[str, Any]] | None = None
    if args.source.isdigit():
        name = f"mission_{args.source}"
        stored = (_request("GET", f"{base}/missions/{args.source}").json().get("profile") or {}).get("fields")
        profile, where = stored, "the mission's float profile"
        # The whole flash log fetched over the radio (LOG_FETCH) when the station holds it, else the
        # mission's export (judge packets only: the fit says what it needs).
        held = httpx.get(f"{base}/missions/{args.source}/flash-log", params={"packets": "true"}, timeout=60.0)
        if held.status_code == 200 and held.json().get("packets"):
            rows = held.json()["packets"]
            print(f"fitting mission {args.source}'s flash log fetched over the radio", file=sys.stderr)
        text = "" if rows else _request("GET", f"{base}/missions/{args.source}.csv").text
    else:
        path = Path(args.source)
        if not path.is_file():
            raise ValueError(f"{path}: no such file (give a MISSION_ID or a CSV file)")
        text = path.read_text(errors="replace")
        name = path.stem
    if args.profile is not None:
        from ..profiles.document import parse

        profile, where = parse(args.profile.read_text(encoding="utf-8")).values, str(args.profile)
    entered = {
        "length_m": args.length,
        "diameter_m": args.diameter,
        "syringe_ml": args.syringe_ml,
        "stroke_ml": args.stroke_ml,
        "water_kg_m3": args.water,
    }
    geo, account = geometry.resolve(entered, profile, where)
    lg = (
        fitlog.from_rows(rows, name, geo.water_kg_m3)
        if rows
        else fitlog.from_csv_text(text, name, geo.water_kg_m3)
    )
    config = _config_lines(args.config) if args.config else []
    started = time.monotonic()

    total = model.plant_runs_budget()

    def progress(runs: int, cost: float) -> None:
        print(f"\rfitting: {runs}/{total} plant runs, cost {cost:.3g}  ", end="", file=sys.stderr, flush=True)

    result = model.fit(lg, geo, progress=progress)
    print(f"\rfitted in {time.monotonic() - started:.1f} s{' ' * 30}", file=sys.stderr)
    args.out.mkdir(parents=True, exist_ok=True)
    stem = str(args.out / f"{name}.fit")
    Path(stem + ".scenario.json").write_text(
        json.dumps(report.scenario(result, name, config), indent=1) + "\n"
    )
    Path(stem + ".report.json").write_text(json.dumps(report.report(result, account), indent=1) + "\n")
    Path(stem + ".png").write_bytes(report.plot_png(result))
    print(report.text(result, account))
    print(f"wrote {stem}.scenario.json (float-sim --scenario), {stem}.report.json, {stem}.png")
    if args.apply:
        lines = command_lines(proposal(result))
        if not args.yes:
            answer = input(f"send {len(lines)} CASCADE_SET lines to the float? [y/N] ")
            if answer.strip().lower() not in ("y", "yes"):
                print("not applied")
                return 0
        for s in proposal(result):
            r = _request(
                "POST",
                f"{base}/commands/CASCADE_SET",
                json={"params": {"name": s["name"], "value": s["value"]}},
            )
            print(f"CASCADE_SET {s['name']} {s['value']}: {r.json()['ack']}")
            for _ in range(100):  # the next command is refused until the float is idle again
                if not _request("GET", f"{base}/status").json().get("command"):
                    break
                time.sleep(0.1)
        r = _request("POST", f"{base}/float/adopt", timeout=60.0).json()
        print(
            f"applied and written to the float's stored profile (hash {r['float']['hash']}); the station "
            "expects this profile from now on"
        )
    return 0


def _config_lines(path: Path) -> list[str]:
    lines = [
        ln.strip() for ln in path.read_text().splitlines() if ln.strip() and not ln.lstrip().startswith("#")
    ]
    bad = [ln for ln in lines if not ln.startswith("CASCADE_SET ") or len(ln.split()) != 3]
    if bad:
        raise ValueError(f"{path}: expected one 'CASCADE_SET name value' per line, got {bad[0]!r}")
    return lines


def _rehearse(args: argparse.Namespace) -> int:
    from ..fit import rehearse

    summary = rehearse.rehearse(json.loads(args.scenario.read_text()), seed=args.seed)
    print(rehearse.text(summary))
    return 0 if summary["pass"] else 1


def _plan(args: argparse.Namespace) -> int:
    from ..cli import _request
    from ..fit import plan

    base = args.url.rstrip("/") + "/api/v1"
    print(f"fitting test plan: {plan.PLAN_PROFILE}, GO, download (up to {args.timeout:g} s)", flush=True)
    body = _request("POST", f"{base}/fit/plan", timeout=args.timeout + 60).json()
    m = body["mission"]
    print(f"mission {m['id']}: {m['record_count']} records stored; the float's own profile and v_max back")
    print(f"next: {body['next']}")
    return 0
