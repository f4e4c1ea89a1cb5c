"""A client built from the station's /openapi.json parses every error body the station sends.

The client is generic: for each answer it finds the operation in the document, takes the schema the
document declares for that status and validates the body against it with openapi-schema-validator
(OpenAPI 3.1, $refs resolved in the document). An answer whose status the document does not declare
for that operation, or whose body does not fit, fails. The errors are provoked for real, on a station
with its embedded float-sim and a control token, served on the network: malformed bodies, a wrong
token, a foreign Host, missing resources, wrong methods, a drill's conflict, an oversized body, bad
parameters, a watcher over its cap of wrong tokens, and commands while a drill holds ESPB unplugged.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from typing import Any

import httpx
import pytest
from harness import RunningStation, run_station
from openapi_schema_validator import OAS31Validator
from referencing import Registry, Resource
from referencing.jsonschema import DRAFT202012
from sim_harness import sim_settings

from float_station.settings import Settings
from float_station.testing import lan_address

SIM = Settings().sim_binary
TOKEN = "error-bodies-token-1234"
pytestmark = pytest.mark.sim


class DocumentClient:
    """HTTP calls whose answers are checked against the document's declared response schemas."""

    def __init__(self, base: str, doc: dict[str, Any]) -> None:
        self.base = base
        self.doc = doc
        self.registry: Registry[Any] = Registry().with_resource(
            "urn:station", Resource.from_contents(doc, default_specification=DRAFT202012)
        )
        self.templates = [(self._regex(p), p) for p in doc["paths"]]

    @staticmethod
    def _regex(template: str) -> re.Pattern[str]:
        return re.compile("^" + re.sub(r"\\\{[^}]+\\\}", "[^/]+", re.escape(template)) + "$")

    def schema_for(self, method: str, path: str, status: int) -> dict[str, Any]:
        op = next(
            (self.doc["paths"][t].get(method.lower()) for rx, t in self.templates if rx.match(path)), None
        )
        if op is None:  # no operation here (an unknown path, a method the path lacks): the error model
            assert status in (404, 405), f"{method} {path} is no operation but answered {status}"
            return {"$ref": "#/components/schemas/ErrorBody"}
        declared = op["responses"]
        assert str(status) in declared, f"{method} {path}: {status} not declared ({sorted(declared)})"
        return declared[str(status)]["content"]["application/json"]["schema"]

    def parse(self, resp: httpx.Response) -> dict[str, Any]:
        req = resp.request
        schema = self.schema_for(req.method, req.url.path, resp.status_code)
        body = resp.json()
        # A $ref into the document is resolved there; an inline schema is taken as it is.
        ref = schema.get("$ref")
        validator = OAS31Validator({"$ref": "urn:station" + ref} if ref else schema, registry=self.registry)
        errors = sorted(validator.iter_errors(body), key=str)
        assert not errors, f"{req.method} {req.url.path} {resp.status_code}: {errors[0].message}; {body}"
        return body

    def call(self, method: str, path: str, **kw: Any) -> tuple[int, dict[str, Any]]:
        with httpx.Client(base_url=self.base, timeout=30) as c:
            resp = c.request(method, path, **kw)
        return resp.status_code, self.parse(resp)


@pytest.fixture(scope="module")
def station(tmp_path_factory: pytest.TempPathFactory) -> Iterator[RunningStation]:
    tmp = tmp_path_factory.mktemp("errors")
    settings = sim_settings(tmp, sim_speed=20.0, ack_timeout_s=2.0, control_token=TOKEN, host="0.0.0.0")
    with run_station(settings, bind="0.0.0.0") as st:
        st.wait_linked(timeout=30)
        yield st


@pytest.fixture(scope="module")
def client(station: RunningStation) -> DocumentClient:
    doc = httpx.get(station.base + "/openapi.json", timeout=30).json()
    return DocumentClient(station.base, doc)


def test_every_error_status_is_declared_with_the_error_model(client: DocumentClient) -> None:
    ref = {"$ref": "#/components/schemas/ErrorBody"}
    for path, item in client.doc["paths"].items():
        for method, op in item.items():
            for status, answer in op["responses"].items():
                if int(status) >= 400:
                    assert answer["content"]["application/json"]["schema"] == ref, (method, path, status)
    assert "HTTPValidationError" not in client.doc["components"]["schemas"]


@pytest.mark.parametrize(
    "method,path,kw,status,reason",
    [
        ("POST", "/api/v1/commands/SYRINGE_SET", {"json": {"params": {"u": 1.5, "dur_s": 1}}}, 422, None),
        ("POST", "/api/v1/commands/SYRINGE_SET", {"json": {"params": {"u": 0.5}}}, 422, "missing"),
        ("POST", "/api/v1/commands/CONTROLLER_SET", {"json": {"params": {"name": "bang"}}}, 422, None),
        (
            "POST",
            "/api/v1/commands/GO",
            {"content": b"{", "headers": {"content-type": "application/json"}},
            422,
            "json_invalid",
        ),
        (
            "POST",
            "/api/v1/commands/GO",
            {"content": b"\xff\xfe{", "headers": {"content-type": "application/json"}},
            400,
            "bad_request",
        ),
        ("GET", "/api/v1/journal", {"params": {"limit": 0}}, 422, "greater_than_equal"),
        ("GET", "/api/v1/missions/42", {}, 404, "not_found"),
        ("GET", "/api/v1/missions/42/replay", {}, 404, "not_found"),
        ("GET", "/api/v1/fit/jobs/42", {}, 404, "not_found"),
        (
            "POST",
            "/api/v1/fit/csv",
            {"content": b"a,b\n1,2\n", "headers": {"content-type": "text/csv"}},
            422,
            "csv_header",
        ),
        # Found by make bench-api as a 500 (csv.Error escaped the fit); now a 422 saying why.
        (
            "POST",
            "/api/v1/fit/csv",
            {
                "content": "company_number,profile_id,time_s,pressure_kpa,depth_m,"
                "phase,sensor_depth_m\nü\rº".encode(),
                "headers": {"content-type": "text/csv"},
            },
            422,
            None,
        ),
        ("POST", "/api/v1/commands/NOPE", {}, 404, "unknown_command"),
        ("GET", "/api/v1/nothing/here", {}, 404, "not_found"),
        ("OPTIONS", "/api/v1/commands/GO", {}, 405, "method_not_allowed"),
        ("GET", "/api/v1/sim/faults", {}, 405, "method_not_allowed"),
        ("POST", "/api/v1/sim/serial/replug", {}, 409, None),
        ("POST", "/api/v1/sim/faults", {"json": {"kind": "battery_sag", "value": 99}}, 422, None),
        (
            "POST",
            "/api/v1/commands/COMPANY_SET",
            {"content": b"{" + b" " * 70_000 + b"}", "headers": {"content-type": "application/json"}},
            413,
            None,
        ),
        ("GET", "/api/v1/status", {"headers": {"Host": "rebound.example"}}, 403, "forbidden"),
        (
            "POST",
            "/api/v1/commands/STOP",
            {"headers": {"Authorization": "Bearer wrong-token-12345"}},
            401,
            None,
        ),
    ],
)
def test_the_client_parses_each_error(
    client: DocumentClient, method: str, path: str, kw: dict[str, Any], status: int, reason: str | None
) -> None:
    got, body = client.call(method, path, **kw)
    assert got == status, body
    assert body["detail"] and body["reason"]
    if reason is not None:
        assert body["reason"] == reason, body


def test_a_validation_error_names_the_field_and_its_range(client: DocumentClient) -> None:
    _, body = client.call("POST", "/api/v1/commands/SYRINGE_SET", json={"params": {"u": 1.5, "dur_s": 1}})
    assert body["field"] == "u" and body["valid"]["min"] == 0 and body["valid"]["max"] == 1, body
    assert "SYRINGE_SET: parameter u must be a number in [0, 1]" in body["detail"]
    _, body = client.call("POST", "/api/v1/commands/CONTROLLER_SET", json={"params": {"name": "bang"}})
    assert body["field"] == "name" and body["valid"]["choices"] == ["cascade", "pid"], body


def test_a_wrong_method_lists_exactly_the_paths_methods(station: RunningStation) -> None:
    for method in ("OPTIONS", "GET", "PUT", "DELETE"):
        resp = httpx.request(method, station.base + "/api/v1/commands/GO", timeout=10)
        assert resp.status_code == 405 and resp.headers["allow"] == "POST", (method, resp.headers)
    resp = httpx.request("DELETE", station.base + "/api/v1/status", timeout=10)
    assert resp.status_code == 405 and resp.headers["allow"] == "GET"
    # The dashboard's pages still answer below /, and never an API path.
    assert httpx.get(station.base + "/", timeout=10).status_code == 200
    assert httpx.get(station.base + "/api/v1/no-such", timeout=10).json()["reason"] == "not_found"


def test_another_computer_gets_401_then_429_as_the_document_says(station: RunningStation) -> None:
    lan = lan_address()
    if lan is None:
        pytest.fail("this machine has no non-loopback address to play another computer from")
    doc = httpx.get(station.base + "/openapi.json", timeout=30).json()
    remote = DocumentClient(f"http://{lan}:{station.settings.http_port}", doc)
    status, body = remote.call("POST", "/api/v1/commands/STOP")
    assert status == 401 and "control token" in body["detail"]
    statuses = [
        remote.call("POST", "/api/v1/commands/STOP", headers={"X-Float-Token": "x" * 20})[0] for _ in range(7)
    ]
    assert statuses[:5] == [401] * 5 and statuses[-1] == 429, statuses


def test_commands_while_a_drill_holds_espb_unplugged_get_the_documented_503(
    client: DocumentClient, station: RunningStation
) -> None:
    status, _ = client.call("POST", "/api/v1/sim/serial/unplug")
    assert status == 200
    try:
        station.wait_status(lambda b: not b["serial"]["connected"], timeout=20)
        status, body = client.call("POST", "/api/v1/commands/PROFILE_GET")
        assert status == 503 and body["reason"] == "link_down", body
        status, body = client.call("POST", "/api/v1/status/refresh")  # issue 22: the refresh is a POST
        assert status == 503 and body["reason"] == "link_down", body
    finally:
        client.call("POST", "/api/v1/sim/serial/replug")
        station.wait_linked(timeout=30)
