"""`float-station float show | diff FILE | apply FILE | export [FILE] | reset | venue FILE ...`: the
team's float profile from a shell, through the running station (venue works offline on the file)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

COMMANDS = ("float",)


def add_parsers(sub: Any, client: Callable[[str, str], argparse.ArgumentParser]) -> None:
    p = client(
        "float", "the float's stored profile against the team's file: show, diff, apply, export, reset"
    )
    ops = p.add_subparsers(dest="op", required=True)
    ops.add_parser("show", help="read the float's profile (CONFIG_GET) and show it beside the expected one")
    d = ops.add_parser(
        "diff", help="the fields where FILE and the float differ, and the commands apply would send"
    )
    d.add_argument("file", type=Path)
    a = ops.add_parser("apply", help="send the commands that differ, then verify the hash (asks first)")
    a.add_argument("file", type=Path)
    a.add_argument("--yes", action="store_true", help="do not ask for confirmation")
    e = ops.add_parser("export", help="write the float's profile as a file (default: stdout)")
    e.add_argument("file", type=Path, nargs="?")
    r = ops.add_parser("reset", help="factory reset: every field of the float's profile back to its default")
    r.add_argument("--yes", action="store_true", help="do not ask for confirmation")
    v = ops.add_parser("venue", help="set a venue preset in FILE (no station needed): fresh or world")
    v.add_argument("file", type=Path)
    v.add_argument("venue", choices=("fresh", "world"))
    v.add_argument("--temperature-c", type=float, help="fresh: the pool's temperature (default 25 C)")
    v.add_argument("--sg", type=float, help="world: specific gravity (default 1.025)")
    v.add_argument("--deep-bottom-m", type=float, help="regional deep target (float bottom), m")
    v.add_argument("--shallow-top-m", type=float, help="regional shallow target (float top), m")
    v.add_argument("--tolerance-m", type=float, help="regional band half-width, m")
    v.add_argument("-o", "--output", type=Path, help="file to write (default: FILE itself)")


def run(args: argparse.Namespace, request: Callable[..., Any]) -> int:
    from .schema import ProfileError

    base = args.url.rstrip("/") + "/api/v1/float"
    try:
        if args.op == "venue":
            return _venue(args)
        if args.op == "show":
            _show(request("POST", f"{base}/read", timeout=60.0).json())
        elif args.op == "diff":
            _print_diff(request("POST", f"{base}/diff", content=_read(args.file), timeout=60.0).json())
        elif args.op == "apply":
            return _apply(args, base, request)
        elif args.op == "export":
            request("POST", f"{base}/read", timeout=60.0)  # CONFIG_GET now; the export is that copy
            text = request("GET", f"{base}/export", timeout=60.0).text
            if args.file:
                args.file.write_text(text, encoding="utf-8")
                print(f"wrote {args.file}", file=sys.stderr)
            else:
                sys.stdout.write(text)
        elif args.op == "reset":
            if not args.yes and not _ask(
                "factory reset: every field of the float's profile back to its default?"
            ):
                print("nothing sent")
                return 1
            body = request("POST", f"{base}/reset", params={"confirm": "true"}, timeout=60.0).json()
            print(f"float profile reset: hash {body['float']['hash']}")
    except (OSError, ProfileError) as exc:
        print(f"float-station float {args.op}: {exc}", file=sys.stderr)
        return 2
    return 0


def _read(path: Path) -> bytes:
    return path.read_bytes()


def _ask(question: str) -> bool:
    try:
        return input(f"{question} [y/N] ").strip().lower() in ("y", "yes")
    except EOFError:
        return False


def _apply(args: argparse.Namespace, base: str, request: Callable[..., Any]) -> int:
    body = _read(args.file)
    plan = request("POST", f"{base}/diff", content=body, timeout=60.0).json()
    _print_diff(plan)
    n = len(plan["commands"])
    if not args.yes and not _ask(f"apply {args.file} to the float ({n} command{'s' * (n != 1)})?"):
        print("nothing sent")
        return 1
    r = request("POST", f"{base}/apply", params={"confirm": "true"}, content=body, timeout=120.0).json()
    if r["verified"]:
        print(
            f"applied and verified: the float's profile hash is {r['hash']} "
            "(the station expects it from now on)"
        )
        return 0
    print(f"applied, but the float's hash is {r['hash']}, not the file's {r['file_hash']}:", file=sys.stderr)
    for d in r["remaining"]:
        print(f"  {d['name']}: float {d['float']}, file {d['file']}", file=sys.stderr)
    return 1


def _show(state: dict[str, Any]) -> None:
    f = state.get("float") or {}
    exp = state.get("expected") or {}
    fv, ev = f.get("fields") or {}, exp.get("fields") or {}
    print(f"float hash {f.get('hash')} ({f.get('source')}{', experiment' if f.get('experiment') else ''})")
    print(f"expected   {exp.get('hash', '-')}" + (f" ({exp.get('path')})" if exp else " (none)"))
    if state.get("expected_error"):
        print(f"expected profile unreadable: {state['expected_error']}")
    differ = {d["name"] for d in state.get("differences", [])}
    for name, value in fv.items():
        mark = "*" if name in differ else " "
        other = f"   expected {ev[name]}" if name in differ else ""
        print(f"{mark} {name:18} {value}{other}")
    if differ:
        print(f"{len(differ)} field(s) differ (*)")


def _print_diff(plan: dict[str, Any]) -> None:
    if plan["same"]:
        print(f"the float already has this profile (hash {plan['float_hash']})")
        return
    print(f"float {plan['float_hash']}  file {plan['file_hash']}")
    for d in plan["differences"]:
        print(f"  {d['name']:18} float {d['float']!s:>12}   file {d['file']!s:>12}")
    for c in plan["commands"]:
        params = " ".join(str(v) for v in c["params"].values())
        print(f"  -> {c['command']} {params}")


def _venue(args: argparse.Namespace) -> int:
    from . import document, venues

    profile = document.parse(_read(args.file))
    out = venues.apply_venue(
        profile,
        args.venue,
        temperature_c=args.temperature_c,
        sg=args.sg,
        deep_bottom_m=args.deep_bottom_m,
        shallow_top_m=args.shallow_top_m,
        tolerance_m=args.tolerance_m,
    )
    target = args.output or args.file
    target.write_text(document.dumps(out), encoding="utf-8")
    print(f"{target}: {out.venue}, water_kg_m3 {out.values['water_kg_m3']:g} (hash {out.hash})")
    return 0
