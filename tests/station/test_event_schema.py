"""Every WebSocket event has a model (events.py): the station publishes nothing its schema does not
describe, the schema it serves is the one committed in docs/ (which the dashboard's unit tests read),
and every REST route answers with a declared response model."""

from __future__ import annotations

import json
from pathlib import Path

import crafted
from fake_espb import FakeEspb
from harness import RunningStation, WsWatcher
from pydantic import BaseModel

from float_station.app import create_app
from float_station.events import EVENTS, event_types, schema
from float_station.settings import Settings

ROOT = Path(__file__).resolve().parents[2]


def _undeclared(model: BaseModel, raw: object) -> list[str]:
    """Keys of ``raw`` (recursively, through nested models) that the model does not declare."""
    if not isinstance(raw, dict):
        return []
    fields = {f.alias or name: (name, f) for name, f in type(model).model_fields.items()}
    out = [k for k in raw if k not in fields]
    for key, (name, _) in fields.items():
        value = getattr(model, name, None)
        if isinstance(value, BaseModel):
            out += [f"{key}.{k}" for k in _undeclared(value, raw.get(key))]
        elif isinstance(value, list):
            for item, raw_item in zip(value, raw.get(key) or [], strict=False):
                if isinstance(item, BaseModel):
                    out += [f"{key}[].{k}" for k in _undeclared(item, raw_item)]
    return out


def test_the_committed_schema_is_the_one_the_station_serves(station: RunningStation) -> None:
    committed = json.loads((ROOT / "docs" / "events.schema.json").read_text())
    assert committed == schema(), "docs/events.schema.json is stale: python -m float_station.events"
    served = station.http.get("/events.schema.json")
    assert served.status_code == 200
    assert served.json() == committed


def test_every_event_of_a_mission_matches_its_model(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    espb.records = crafted.mission()
    espb.announce_total = True
    assert station.http.post("/commands/GO").status_code == 200
    assert station.http.post("/commands/PROFILE_SET", json={"params": {"x": 1}}).status_code == 422
    r = station.http.post("/missions/download", params={"timeout_s": 10})
    assert r.status_code == 200, r.text
    ws.wait_for(lambda e: e["type"] == "mission")
    espb.go_away()
    ws.wait_for(lambda e: e["type"] == "serial" and not e["connected"], timeout=10)
    seen = set()
    for raw in list(ws.events):
        event = EVENTS.validate_python(raw)  # raises for a type or field that does not fit
        assert not _undeclared(event, raw), (raw["type"], _undeclared(event, raw))
        seen.add(raw["type"])
    # The mission's path through the station: each of these came and fit its model.
    must = {
        "snapshot",
        "line",
        "status",
        "command",
        "ack",
        "packet",
        "record",
        "download",
        "verdict",
        "mission",
    }
    assert must <= seen, must - seen
    assert seen <= set(event_types())


def test_every_rest_route_declares_its_response_model() -> None:
    doc = create_app(Settings()).openapi()
    bare = []
    for path, ops in doc["paths"].items():
        for method, op in ops.items():
            content = op["responses"].get("200", {}).get("content", {})
            if "text/csv" in content or "image/png" in content:
                continue  # a file (CSV, a plot), not JSON
            body = content.get("application/json", {}).get("schema", {})
            if method == "post" and path == "/api/v1/commands/{name}":
                continue  # unknown names: always 404
            if not body or body == {} or (body.get("type") == "object" and "additionalProperties" in body):
                bare.append(f"{method.upper()} {path}")
    # The one untyped answer is the JSON Schema document itself.
    assert bare == ["GET /api/v1/events.schema.json"], bare
