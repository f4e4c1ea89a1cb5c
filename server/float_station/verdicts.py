"""Each mission's MATE verdict, computed once and kept in the store beside the mission.

A mission's records never change once stored, so its verdict is computed when it is stored and read
back after that; ``list_missions`` reads pass/fail from one query instead of judging every mission on
every request. The stored verdict is tagged with the judge that made it (the rules and the text of
mate.py): a station with other rules, or a newer mate.py, computes it again and replaces it. A
database from before the verdicts table is filled lazily, the first time each verdict is asked for.
"""

from __future__ import annotations

import asyncio
import hashlib
import json
from dataclasses import asdict
from pathlib import Path
from typing import Any

from . import mate
from .heavy import HeavyWork
from .store import Store, read_records

_MATE_SOURCE = hashlib.sha256(Path(mate.__file__).read_bytes()).hexdigest()


def judge_key(rules: mate.Rules) -> str:
    """Which judge computed a verdict: these rules and this mate.py."""
    text = json.dumps(asdict(rules), sort_keys=True) + _MATE_SOURCE
    return hashlib.sha256(text.encode()).hexdigest()[:16]


class Verdicts:
    def __init__(self, store: Store, rules: mate.Rules) -> None:
        self.store = store
        self.rules = rules
        self.judge = judge_key(rules)
        self._other: dict[tuple[int, str], dict[str, Any]] = {}  # (mission, judge) -> verdict

    def under(self, mission_id: int, rules: mate.Rules) -> dict[str, Any]:
        """A mission judged by other rules (a fit plan's own, mission_kind.py): computed once per station
        run and kept in memory (the table keeps each mission's MATE verdict)."""
        key = (mission_id, judge_key(rules))
        if key not in self._other:
            if len(self._other) >= 256:
                self._other.clear()
            self._other[key] = mate.verdict([r["packet"] for r in self.store.records(mission_id)], rules)
        return self._other[key]

    async def under_async(
        self, mission_id: int, rules: mate.Rules, heavy: HeavyWork, client: str, operator: bool
    ) -> dict[str, Any]:
        """``under`` for a route: judged in a worker process within the requester's budget, then kept."""
        key = (mission_id, judge_key(rules))
        if key not in self._other:
            verdict = await heavy.run(client, operator, judge_stored, str(self.store.path), mission_id, rules)
            if len(self._other) >= 256:
                self._other.clear()
            self._other[key] = verdict
        return self._other[key]

    def of(self, mission_id: int) -> dict[str, Any]:
        """The verdict of a stored mission (computed and kept if this judge has not yet)."""
        stored = self.store.verdict(mission_id, self.judge)
        if stored is not None:
            return stored
        return self.judge_mission(mission_id)

    async def of_async(
        self, mission_id: int, heavy: HeavyWork, client: str, operator: bool
    ) -> dict[str, Any]:
        """``of`` for a route: the stored verdict read off the event loop, or the mission judged in a
        worker process within the requester's budget (heavy.py) and kept."""
        loop = asyncio.get_running_loop()
        stored = await loop.run_in_executor(None, self.store.verdict, mission_id, self.judge)
        if stored is not None:
            return stored
        verdict = await heavy.run(
            client, operator, judge_stored, str(self.store.path), mission_id, self.rules
        )
        await loop.run_in_executor(None, self.store.save_verdict, mission_id, self.judge, verdict)
        return verdict

    def judge_mission(self, mission_id: int) -> dict[str, Any]:
        """Compute a mission's verdict from its records and keep it (a mission just stored)."""
        verdict = mate.verdict([r["packet"] for r in self.store.records(mission_id)], self.rules)
        self.store.save_verdict(mission_id, self.judge, verdict)
        return verdict

    def provisional(self, packets: list[dict[str, Any]]) -> dict[str, Any]:
        """The verdict on the records of a download still arriving (not stored: they are not a mission)."""
        return mate.verdict(packets, self.rules)

    def passes(self, mission_ids: list[int]) -> dict[int, bool]:
        """Pass/fail of these missions: stored ones in one query, any other judged now and kept."""
        known = self.store.verdict_passes(self.judge)
        return {i: known[i] if i in known else bool(self.judge_mission(i)["pass"]) for i in mission_ids}


def judge_stored(db_path: str, mission_id: int, rules: mate.Rules) -> dict[str, Any]:
    """A stored mission's verdict, judged in a worker process from its own read of the records."""
    return mate.verdict([r["packet"] for r in read_records(db_path, mission_id)], rules)


class Provisional:
    """The verdict on a download as its records arrive, in amortised O(1) per record: the judge runs
    again once the records have grown by 1/GROWTH since its last run (every record while there are
    fewer than GROWTH), so n records cost O(n) judging in all, however long the download; ``final``
    judges them all once more at the end. (Judging every record again was quadratic: a 2500-record
    download held the event loop for tens of seconds.)"""

    GROWTH = 16

    def __init__(self, rules: mate.Rules, packets: list[dict[str, Any]] | None = None) -> None:
        self.rules = rules
        self.packets: list[dict[str, Any]] = list(packets or [])
        self._next = len(self.packets) + 1
        self.last: dict[str, Any] | None = None
        self.judged = 0  # records the last verdict judged

    def add(self, packet: dict[str, Any]) -> dict[str, Any] | None:
        """One more record; the verdict when it was judged again now, else None (``last`` stands)."""
        self.packets.append(packet)
        n = len(self.packets)
        if n < self._next:
            return None
        self.last = mate.verdict(self.packets, self.rules)
        self.judged = n
        self._next = n + max(1, n // self.GROWTH)
        return self.last

    def final(self) -> dict[str, Any]:
        if self.last is None or self.judged < len(self.packets):
            self.last = mate.verdict(self.packets, self.rules)
            self.judged = len(self.packets)
        return self.last

    @property
    def stale(self) -> bool:
        return self.judged < len(self.packets)
