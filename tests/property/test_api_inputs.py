"""Every REST route answers malformed, oversized and out-of-range input with a 4xx and a message.

Schemathesis generates the inputs from the station's own /openapi.json (negative mode: wrong types,
missing or extra fields, values outside the declared ranges) and sends them to a real station wired
to a real float-sim; hand-written cases add what a schema cannot express (NaN and 1e999 literals,
megabyte bodies, ids beyond SQLite's integer range, booleans for numbers, broken encodings). A 5xx
is a defect: an open one is marked xfail(strict=True) with its entry in /tmp/fs-status/fuzz.md, so
it stays visible and the mark fails as soon as the station is fixed. The five found so far (S1..S5)
are fixed and these tests now guard them.
"""

from __future__ import annotations

import json
from typing import Any

import httpx
import pytest
import schemathesis
from harness import RunningStation
from hypothesis import HealthCheck, given, settings
from schemathesis import GenerationMode
from schemathesis.core import NOT_SET

from float_station.app import create_app
from float_station.protocol import COMMANDS
from float_station.settings import Settings

SIM = Settings().sim_binary
pytestmark = pytest.mark.sim

# The schema as the station publishes it (building the app does not start anything).
SCHEMA = schemathesis.openapi.from_dict(create_app(Settings()).openapi())
OPERATIONS = {op.label: op for op in (r.ok() for r in SCHEMA.get_all_operations())}
# Operations with inputs a client can get wrong (POST /commands/{name} takes any name: it answers 404
# with the valid names, tested below).
# Not the Simulator panel's drills: a valid request among the cases (an optional body left out, an
# undeclared query parameter) would unplug ESPB or slow the pool under every case after it; their bad
# input is tested in tests/integration/test_sim_drills.py.
WITH_INPUT = sorted(
    label
    for label, op in OPERATIONS.items()
    if (op.body or any(True for _ in op.iter_parameters()))
    and label != "POST /api/v1/commands/{name}"
    and not label.startswith("POST /api/v1/sim")
    # GO (its force_profile query) and the float-profile POSTs: a valid case among the negatives would
    # fly a mission or rewrite the float's profile under the cases after it; their bad input is tested
    # in tests/station/test_float_profile.py.
    and label != "POST /api/v1/commands/GO"
    and not label.startswith("POST /api/v1/float")
)
# Positive inputs only where a valid request cannot move the float or wait for minutes.
SAFE_GET = sorted(label for label in OPERATIONS if label.startswith("GET "))

EXAMPLES = settings(
    max_examples=8,
    derandomize=True,
    deadline=None,
    database=None,
    suppress_health_check=list(HealthCheck),
)


def _message(resp: Any) -> str:
    try:
        body = resp.json()
    except ValueError:
        return ""
    detail = body.get("detail") if isinstance(body, dict) else None
    return detail if isinstance(detail, str) else ""


def _harmless(op: Any, case: schemathesis.Case) -> bool:
    """Negative cases that are valid HTTP all the same: an undeclared query parameter (ignored, as
    HTTP APIs do) or a left-out body where the body is optional (commands without parameters)."""
    declared = {p.name for p in op.query}
    if case.query and set(case.query) - declared:
        return True
    body_required = bool(op.definition.raw.get("requestBody", {}).get("required", False))
    return (case.body is None or case.body is NOT_SET) and not body_required


def _check_rejected(op: Any, case: schemathesis.Case, resp: Any) -> None:
    shown = case.as_curl_command()
    assert resp.status_code < 500, f"{resp.status_code} for {shown}: {resp.text[:300]}"
    if resp.status_code < 400 and _harmless(op, case):
        return
    assert 400 <= resp.status_code < 500, f"invalid input accepted ({resp.status_code}): {shown}"
    assert _message(resp), f"{resp.status_code} without a message for {shown}: {resp.text[:300]}"


@pytest.mark.parametrize("label", WITH_INPUT)
def test_generated_bad_input_gets_a_4xx_with_a_message(sim_station: RunningStation, label: str) -> None:
    op = OPERATIONS[label]

    @EXAMPLES
    @given(case=op.as_strategy(GenerationMode.NEGATIVE))
    def run(case: schemathesis.Case) -> None:
        _check_rejected(op, case, case.call(base_url=sim_station.base, timeout=30))

    run()


@pytest.mark.parametrize("label", SAFE_GET)
def test_generated_valid_reads_never_answer_5xx(sim_station: RunningStation, label: str) -> None:
    op = OPERATIONS[label]

    @EXAMPLES
    @given(case=op.as_strategy(GenerationMode.POSITIVE))
    def run(case: schemathesis.Case) -> None:
        resp = case.call(base_url=sim_station.base, timeout=30)
        assert resp.status_code < 500, f"{resp.status_code} for {case.as_curl_command()}: {resp.text[:300]}"
        if resp.status_code >= 400:
            assert _message(resp), f"{resp.status_code} without a message: {resp.text[:300]}"

    run()


# ---- what a schema cannot express -------------------------------------------------------------------

WITH_NUMBERS = [c for c in COMMANDS if any(p.kind != "text" for p in c.params)]


def _post(st: RunningStation, path: str, content: bytes, ctype: str = "application/json") -> httpx.Response:
    with httpx.Client(base_url=st.base, timeout=30) as c:  # a fresh connection per request
        return c.post(path, content=content, headers={"content-type": ctype})


def _get(st: RunningStation, path: str) -> httpx.Response:
    with httpx.Client(base_url=st.base, timeout=30) as c:
        return c.get(path)


def _assert_4xx(resp: httpx.Response) -> None:
    assert 400 <= resp.status_code < 500, f"{resp.status_code}: {resp.text[:300]}"
    assert _message(resp), f"no message: {resp.text[:300]}"


@pytest.mark.parametrize("spec", WITH_NUMBERS, ids=lambda c: c.name)
@pytest.mark.parametrize(
    "edge",
    [
        "below",
        "above",
        "2**64",
        "-2**64",
        "string",
        "bool",  # found accepted as 1/0 (fuzz.md S5); fixed since
        "null",
    ],
)
def test_out_of_range_parameters_are_named_with_their_range(
    sim_station: RunningStation, spec: Any, edge: str
) -> None:
    p = next(q for q in spec.params if q.kind != "text")
    value: Any = {
        "below": p.min - (1 if p.kind != "f32" else max(1e-3, abs(p.min) * 0.01)),
        "above": p.max + (1 if p.kind != "f32" else max(1e-3, abs(p.max) * 0.01)),
        "2**64": 2**64,
        "-2**64": -(2**64),
        "string": "12abc",
        "bool": True,
        "null": None,
    }[edge]
    others = {q.name: q.min for q in spec.params if q.name != p.name}
    resp = _post(
        sim_station,
        f"/api/v1/commands/{spec.name}",
        json.dumps({"params": {p.name: value, **others}}).encode(),
    )
    _assert_4xx(resp)
    if edge in ("below", "above", "2**64", "-2**64"):
        assert p.name in _message(resp), _message(resp)


# Found as a 500 (fuzz.md S3: the 422 handler could not encode a NaN input back); fixed since.
@pytest.mark.parametrize("literal", ["NaN", "Infinity", "-Infinity", "1e999"])
def test_non_finite_json_numbers_are_rejected_with_a_message(
    sim_station: RunningStation, literal: str
) -> None:
    resp = _post(
        sim_station, "/api/v1/commands/SYRINGE_SET", f'{{"params": {{"u": {literal}, "dur_s": 1}}}}'.encode()
    )
    _assert_4xx(resp)


@pytest.mark.parametrize(
    "body,ctype",
    [
        (b'{"params": {"company": "' + b"x" * 1_000_000 + b'"}}', "application/json"),  # 1 MB text parameter
        (b'{"params": {"u": 0.5, "dur_s": 1, "pad": "' + b"y" * 2_000_000 + b'"}}', "application/json"),
        (b"[" * 100_000, "application/json"),  # nesting beyond the JSON parser's recursion limit
        (b"\xff\xfe\x00{", "application/json"),  # not UTF-8
        (b"{", "application/json"),  # truncated
        (b"params=1", "application/x-www-form-urlencoded"),
        (b"", "application/json"),
    ],
    ids=["1MB-text", "2MB-extra-field", "deep-nesting", "not-utf8", "truncated", "form", "empty"],
)
@pytest.mark.parametrize("command", ["COMPANY_SET", "SYRINGE_SET"])
def test_oversized_and_broken_bodies_get_a_4xx(
    sim_station: RunningStation, body: bytes, ctype: str, command: str
) -> None:
    resp = _post(sim_station, f"/api/v1/commands/{command}", body, ctype)
    _assert_4xx(resp)


def test_unknown_command_names_the_valid_ones(sim_station: RunningStation) -> None:
    resp = _post(sim_station, "/api/v1/commands/" + "X" * 5000, b"{}")
    _assert_4xx(resp)
    assert "GO" in _message(resp)


@pytest.mark.parametrize(
    "path", ["/api/v1/missions/1", "/api/v1/missions/1.csv", "/api/v1/missions/424242/verdict"]
)
def test_missing_missions_are_404_with_the_stored_ids(sim_station: RunningStation, path: str) -> None:
    resp = _get(sim_station, path)
    assert resp.status_code == 404 and "stored missions" in _message(resp), resp.text[:300]


@pytest.mark.parametrize(
    "path",
    [
        "/api/v1/missions/9223372036854775808",
        "/api/v1/missions/99999999999999999999.csv",
        "/api/v1/missions/99999999999999999999/verdict",
        "/api/v1/journal?after_id=9223372036854775808",
    ],
)
# Found as 500s (fuzz.md S1/S2: sqlite3 OverflowError); fixed since, kept as a regression test.
def test_ids_beyond_sqlite_range_are_4xx(sim_station: RunningStation, path: str) -> None:
    resp = _get(sim_station, path)
    _assert_4xx(resp)


@pytest.mark.parametrize(
    "query",
    ["timeout_s=0", "timeout_s=-1", "timeout_s=3601", "timeout_s=nan", "timeout_s=1e400", "timeout_s=abc"],
)
def test_download_timeout_out_of_range(sim_station: RunningStation, query: str) -> None:
    _assert_4xx(_post(sim_station, f"/api/v1/missions/download?{query}", b""))
