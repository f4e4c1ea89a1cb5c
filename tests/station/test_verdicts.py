"""A mission's MATE verdict is computed once, when the mission is stored, and read back after that:
listing missions does not judge them again; an older database without stored verdicts is filled in
lazily and loses nothing; other rules (another judge) get their own verdict."""

from __future__ import annotations

import sqlite3
from pathlib import Path
from typing import Any

import crafted
import pytest

from float_station import mate, verdicts
from float_station.store import Store
from float_station.verdicts import Verdicts


def _store_mission(store: Store, records: list[str]) -> int:
    mission_id, _ = store.add_mission(
        started_at=1.0,
        complete=True,
        records=[(float(i), r) for i, r in enumerate(records)],
        predescent=None,
        predescent_live=None,
        predescent_live_at=None,
        port="test",
    )
    return mission_id


@pytest.fixture
def judged(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """How many packets each call of mate.verdict judged (one entry per call)."""
    calls: list[int] = []
    real = mate.verdict

    def counting(packets: list[dict[str, Any]], rules: mate.Rules | None = None) -> dict[str, Any]:
        calls.append(len(packets))
        return real(packets, rules)

    monkeypatch.setattr(verdicts.mate, "verdict", counting)
    return calls


def test_a_stored_verdict_is_read_back_not_recomputed(tmp_path: Path, judged: list[int]) -> None:
    store = Store(tmp_path / "s.sqlite3")
    v = Verdicts(store, mate.Rules())
    good = _store_mission(store, crafted.mission())
    bad = _store_mission(store, crafted.mission()[:10])
    assert v.judge_mission(good)["pass"] is True  # as the download manager does on storing
    assert v.judge_mission(bad)["pass"] is False
    assert len(judged) == 2
    for _ in range(5):
        assert v.passes([good, bad]) == {good: True, bad: False}
        assert v.of(good)["pass"] is True
    assert len(judged) == 2, "listing and reading verdicts judged the missions again"
    store.close()


def test_an_older_database_gets_its_verdicts_filled_lazily_and_loses_nothing(
    tmp_path: Path, judged: list[int]
) -> None:
    path = tmp_path / "old.sqlite3"
    store = Store(path)
    mid = _store_mission(store, crafted.mission())
    before = store.records(mid)
    store.close()
    with sqlite3.connect(path) as db:  # as a station from before the verdicts table left it
        db.execute("DROP TABLE verdicts")
    store = Store(path)
    v = Verdicts(store, mate.Rules())
    assert v.passes([mid]) == {mid: True}
    assert len(judged) == 1
    assert v.of(mid)["pass"] is True and len(judged) == 1  # filled in once, then read back
    assert store.records(mid) == before
    store.close()


def test_other_rules_are_another_judge_with_their_own_verdict(tmp_path: Path, judged: list[int]) -> None:
    store = Store(tmp_path / "s.sqlite3")
    mid = _store_mission(store, crafted.mission())
    assert Verdicts(store, mate.Rules()).of(mid)["pass"] is True
    strict = Verdicts(store, mate.Rules(min_packets=500))
    assert strict.judge != Verdicts(store, mate.Rules()).judge
    assert strict.of(mid)["pass"] is False  # not the first judge's stored answer
    assert len(judged) == 2
    store.close()
