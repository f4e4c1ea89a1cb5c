"""The float profile at the station: its canonical text and hash (float_profile.py, the same as ESPA's),
the STATUS line's ``| CFG <hash>``, and CASCADE_SET / CASCADE_TRY / CONFIG_SET checked per field
before anything reaches the radio (422 naming the field and its range)."""

from __future__ import annotations

import math
import zlib

import pytest
from fake_espb import FakeEspb
from harness import RunningStation

from float_station import float_profile as fp
from float_station import protocol as p


def test_canonical_text_is_every_field_in_contract_order_with_float32_values() -> None:
    values = fp.defaults()
    text = fp.canonical_text(values)
    lines = text.splitlines()
    assert [line.split("=")[0] for line in lines] == [f.name for f in fp.FIELDS]
    assert "float_length_m=0.600000024" in lines  # %.9g of the float32 0.6, as ESPA prints it
    assert "count=2" in lines and "company=EX01" in lines and "controller=cascade" in lines
    assert fp.profile_hash(values) == f"{zlib.crc32(text.encode()):08x}"
    changed = {**values, "float_length_m": 0.8}
    assert fp.profile_hash(changed) != fp.profile_hash(values)
    # A value that rounds to the same float32 is the same profile.
    assert fp.profile_hash({**values, "float_length_m": 0.6000000001}) == fp.profile_hash(values)
    with pytest.raises(KeyError):
        fp.canonical_text({k: v for k, v in values.items() if k != "syringe_ml"})


def test_field_checks_name_the_field_and_its_range() -> None:
    length = fp.FIELDS_BY_NAME["float_length_m"]
    assert length.check(0.8) is None
    assert length.check(1.5) == "float_length_m must be 0.3..1.2 m; got 1.5"
    assert length.check(math.nan) is not None and length.check(True) is not None
    assert fp.FIELDS_BY_NAME["count"].check(2.5) is not None
    assert (
        fp.FIELDS_BY_NAME["controller"].check("bang") == "controller must be one of cascade, pid; got 'bang'"
    )


def test_status_line_carries_the_profile_hash() -> None:
    plain = p.parse_line("CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: -70", 1.0)
    assert isinstance(plain, p.StatusLine) and plain.status.config_hash is None
    both = p.parse_line(
        "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: -70 | HIL | CFG 0a1b2c3d", 1.0
    )
    assert isinstance(both, p.StatusLine)
    assert both.status.hil is True and both.status.config_hash == "0a1b2c3d"
    assert both.status.as_dict()["config_hash"] == "0a1b2c3d"
    cfg = p.parse_line("CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: -70 | CFG deadbeef", 1.0)
    assert isinstance(cfg, p.StatusLine) and cfg.status.config_hash == "deadbeef" and not cfg.status.hil
    for bad in ("| CFG DEADBEEF", "| CFG 123", "| CFG 0a1b2c3d | HIL"):
        line = p.parse_line(f"CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: -70 {bad}", 1.0)
        assert not isinstance(line, p.StatusLine), bad


@pytest.mark.parametrize(
    ("name", "params", "needles"),
    [
        (
            "CASCADE_SET",
            {"name": "float_length_m", "value": 1.5},
            ["float_length_m must be 0.3..1.2 m", "1.5"],
        ),
        ("CASCADE_SET", {"name": "water_kg_m3", "value": 900}, ["water_kg_m3 must be 980..1050 kg/m^3"]),
        ("CASCADE_SET", {"name": "hull_diameter_m", "value": 0.1}, ["not a field it sets", "float_length_m"]),
        ("CASCADE_TRY", {"name": "v_max_mps", "value": 2}, ["v_max_mps must be 0.01..0.6 m/s"]),
        ("CONFIG_SET", {"name": "syringe_ml", "value": 1000}, ["syringe_ml must be 2..300 mL"]),
        ("CONFIG_SET", {"name": "deep_bottom_m", "value": 2.5}, ["not a field it sets", "hull_diameter_m"]),
        ("CONFIG_SET", {"name": "bogus", "value": 1}, ["'bogus' is not a field it sets"]),
    ],
)
def test_profile_fields_are_checked_per_name_before_the_radio(
    station: RunningStation, espb: FakeEspb, name: str, params: dict, needles: list[str]
) -> None:
    r = station.http.post(f"/commands/{name}", json={"params": params})
    assert r.status_code == 422, r.text
    for needle in needles:
        assert needle in r.text, (needle, r.text)
    assert not any(line.startswith(name) for line in espb.received), "nothing reached ESPB"


def test_a_valid_profile_field_reaches_espb(station: RunningStation, espb: FakeEspb) -> None:
    r = station.http.post("/commands/CONFIG_SET", json={"params": {"name": "hull_diameter_m", "value": 0.15}})
    assert r.status_code == 200, r.text
    espb.wait_received(lambda line: line == "CONFIG_SET hull_diameter_m 0.15")


def test_every_field_takes_the_ends_of_its_own_range() -> None:
    # 0.005 or 1.2 is no float32 exactly: the station compares as the float does, in float32.
    for field in fp.FIELDS:
        if field.type == "text":
            continue
        for end in (field.min, field.max):
            assert field.check(int(end) if field.type == "i32" else end) is None, (field.name, end)


def test_a_value_beyond_float32_is_refused_with_the_range_not_a_crash() -> None:
    # schemathesis sent kw_per_s 2.8e120 in a file: packing it as a float32 raised (a 500).
    why = fp.fields_set_by("CASCADE_SET")["kw_per_s"].check(2.8e120)
    assert why is not None and why.startswith("kw_per_s must be")


def test_an_integer_beyond_any_float_is_refused_with_the_range_not_a_crash() -> None:
    # A file's 1 followed by 400 zeros is valid JSON: math.isfinite raised OverflowError (a 500 on
    # /float/diff, /float/apply and /float/venue).
    huge = 10**400
    for f in fp.FIELDS:
        if f.type != "text":
            why = f.check(huge)
            assert why is not None and why.startswith(f"{f.name} must be"), f.name
            assert f.check(-huge) is not None
