"""Generate every language's copy of the contract from contract/float_contract.json.

    python3 tools/contract/gen.py          write the generated files (``make contract``)
    python3 tools/contract/gen.py --check  exit 1 when a generated file differs (``make lint``)

Standard library only. The JSON is checked first (numbers unique and append-only from 1, slots inside
the 32-byte payload and not overlapping, known types, reply kinds, preconditions and jobs), so a bad
edit fails here with the command it is about, not in three compilers.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
CONTRACT = ROOT / "contract" / "float_contract.json"
CPP_CONTRACT = ROOT / "firmware" / "include" / "contract_gen.h"
CPP_COMMANDS = ROOT / "firmware" / "include" / "commands_gen.h"
PYTHON = ROOT / "server" / "float_station" / "contract_gen.py"
JS = ROOT / "web" / "src" / "contract.js"

sys.path.insert(0, str(Path(__file__).resolve().parent))  # the emitters beside this file
from contract_model import ContractError, check  # noqa: E402
from emit_cpp import cpp_commands, cpp_contract  # noqa: E402
from emit_data import js, python  # noqa: E402

__all__ = ["ContractError", "check", "load", "outputs", "main"]


def load(path: Path = CONTRACT) -> dict[str, Any]:
    doc = json.loads(path.read_text(encoding="utf-8"))
    check(doc)
    return doc


def outputs(doc: dict[str, Any]) -> dict[Path, str]:
    return {
        CPP_CONTRACT: cpp_contract(doc),
        CPP_COMMANDS: cpp_commands(doc),
        PYTHON: python(doc),
        JS: js(doc),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="fail when a generated file is out of date")
    args = ap.parse_args(argv)
    try:
        doc = load()
    except (ContractError, KeyError, json.JSONDecodeError) as exc:
        print(f"{CONTRACT.relative_to(ROOT)}: {exc}", file=sys.stderr)
        return 2
    stale = []
    for path, text in outputs(doc).items():
        current = path.read_text(encoding="utf-8") if path.exists() else None
        if current == text:
            continue
        if args.check:
            stale.append(str(path.relative_to(ROOT)))
        else:
            path.write_text(text, encoding="utf-8")
            print(f"wrote {path.relative_to(ROOT)}")
    if stale:
        print("generated files out of date (run `make contract`): " + ", ".join(stale), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
