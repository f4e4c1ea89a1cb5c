"""Mission exports: the spec's CSV columns in order, and the whole mission as JSON."""

from __future__ import annotations

import csv
import io
import json
import math
import re
from typing import Any

from . import contract_gen
from .protocol import current_phase, packet_problem

# The spec's CSV columns (company number, profile id, time, pressure, judge/reference depth, phase, raw
# sensor depth), from the contract. Keys a record carries beyond these follow, in first-seen order.
SPEC_COLUMNS = contract_gen.SPEC_COLUMNS


def _exact(raw: str) -> dict[str, Any]:
    """The packet with numbers kept as the float wrote them (``35.00`` stays ``35.00``); a NaN,
    Infinity or out-of-range value (stored as received) is an empty cell, like any missing value."""
    try:
        obj = json.loads(raw, parse_float=_finite_text, parse_int=_Number, parse_constant=lambda _: None)
    except ValueError:
        return {}
    if not isinstance(obj, dict):
        return {}
    return current_phase(
        {
            k: None if isinstance(v, _Number) and packet_problem(float(v), str(k)) is not None else v
            for k, v in obj.items()
        }
    )


class _Number(str):
    """A number's text as the float wrote it."""


def _finite_text(text: str) -> str | None:
    return _Number(text) if math.isfinite(float(text)) else None  # 1e999 reads as infinity


def mission_csv(records: list[dict[str, Any]]) -> str:
    rows = [_exact(r["raw"]) for r in records]
    for row, r in zip(rows, records, strict=True):
        if r.get("utc_ms") is not None and "utc_ms" not in row:
            row["utc_ms"] = str(r["utc_ms"])  # the flash CSV's column, left out on the radio (utc.py)
    extra: list[str] = []
    for row in rows:
        for key in row:
            if key not in SPEC_COLUMNS and key not in extra:
                extra.append(key)
    columns = list(SPEC_COLUMNS) + extra
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\r\n")  # RFC 4180, like the float's own CSV
    writer.writerow([_safe_cell(c) for c in columns])  # keys come from the float: neutralised too
    for row in rows:
        writer.writerow([_safe_cell(row.get(c)) for c in columns])
    return out.getvalue()


_FORMULA_START = ("=", "+", "-", "@", "\t", "\r")
_NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")


def _safe_cell(value: Any) -> Any:
    """A cell no spreadsheet runs as a formula: text starting with = + - @ (or a tab / CR) gets a
    leading quote; numbers stay numbers (``-0.02`` is a depth, not a formula)."""
    if value is None:
        return ""
    if isinstance(value, str) and value.startswith(_FORMULA_START) and not _NUMBER.fullmatch(value):
        return "'" + value
    return value
