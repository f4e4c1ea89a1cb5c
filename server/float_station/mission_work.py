"""A stored mission's heavy answers (its detail with every record, CSV, JSON), built in a worker process
(heavy.py) from the worker's own read of the records: serialising thousands of records never runs on
the station's event loop nor holds the interpreter lock the loop needs. Each body is exactly what the
route would have sent (the same schema and JSON encoding as FastAPI's)."""

from __future__ import annotations

import json
from typing import Any

from . import mate
from .export import mission_csv
from .schemas import MissionDetail
from .sheet import sheet_csv, sheet_metadata
from .store import read_records


def _json(content: Any) -> bytes:
    # Starlette's JSONResponse encoding, so a body built here reads as the route's own.
    return json.dumps(
        content, ensure_ascii=False, allow_nan=False, indent=None, separators=(",", ":")
    ).encode()


def detail_body(db_path: str, mission: dict[str, Any], verdict: dict[str, Any]) -> bytes:
    """GET /missions/{id}: the mission, its records and verdict, as MissionDetail."""
    records = read_records(db_path, int(mission["id"]))
    model = MissionDetail.model_validate({**mission, "records": records, "verdict": verdict})
    return _json(model.model_dump(mode="json", by_alias=True))


def csv_body(db_path: str, mission_id: int) -> bytes:
    """GET /missions/{id}.csv: the spec's columns in order, then any extra keys (export.py)."""
    return mission_csv(read_records(db_path, mission_id)).encode()


def json_body(db_path: str, mission: dict[str, Any], verdict: dict[str, Any]) -> bytes:
    """GET /missions/{id}.json: the whole mission as one document."""
    records = [r["packet"] for r in read_records(db_path, int(mission["id"]))]
    return _json({"mission": mission, "records": records, "verdict": verdict})


def sheet_body(
    db_path: str, mission_id: int, verdict: dict[str, Any], rules: mate.Rules, judge_only: bool
) -> bytes:
    """GET /missions/{id}.sheet.csv and .judge.csv: the spreadsheet's columns (sheet.py)."""
    return sheet_csv(read_records(db_path, mission_id), verdict, rules, judge_only=judge_only).encode()


def meta_body(
    db_path: str,
    mission: dict[str, Any],
    verdict: dict[str, Any],
    rules: mate.Rules,
    kinded: dict[str, Any],
) -> bytes:
    """GET /missions/{id}.meta.json: the sheet's metadata (sheet.py)."""
    records = read_records(db_path, int(mission["id"]))
    return _json(
        sheet_metadata(mission, records, verdict, rules, kinded["kind"], kinded["go_at"], kinded["judged"])
    )
