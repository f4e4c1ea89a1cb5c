"""The signal grammar is written twice, by the firmware's emitters (protocol/signals.h) and by the
station's parser (signals.py): every line the emitters can write (build/signal_examples, every type
with all its optional fields and with none) must parse as its typed event, and between them they must
use every type and every key the parser knows, so neither side can add one alone."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from float_station import protocol as p
from float_station import signals as s

EXAMPLES = Path(__file__).resolve().parents[2] / "build" / "signal_examples"

pytestmark = pytest.mark.built(EXAMPLES)


def _lines() -> list[str]:
    out = subprocess.run([str(EXAMPLES)], check=True, capture_output=True, text=True, timeout=10)
    return out.stdout.splitlines()


def test_every_emitted_signal_parses_as_its_typed_event() -> None:
    lines = _lines()
    assert len(lines) >= len(s.SIGNALS)
    for line in lines:
        ev = p.parse_line(line, 1.0)
        assert isinstance(ev, s.SignalLine) and not isinstance(ev, s.UnknownSignal), (line, ev)
        cls, spec = s.SIGNALS[ev.sig]
        assert type(ev) is cls, line
        wire_keys = {key for key, _ in spec.values()}
        assert set(ev.fields) <= wire_keys, f"{line}: keys the station does not know"


def test_the_emitters_use_every_type_and_key_the_parser_knows() -> None:
    seen: dict[str, set[str]] = {}
    for line in _lines():
        ev = p.parse_line(line, 1.0)
        assert isinstance(ev, s.SignalLine), line
        seen.setdefault(ev.sig, set()).update(ev.fields)
    assert set(seen) == set(s.SIGNALS)
    for sig, (_, spec) in s.SIGNALS.items():
        assert seen[sig] == {key for key, _ in spec.values()}, sig
