"""Each mission's MATE verdict, computed once and kept in the store beside the mission.

A mission's records never change once stored, so its verdict is computed when it is stored and read
back after that; ``list_missions`` reads pass/fail from one query instead of judging every mission on
every request. The stored verdict is tagged with the judge that made it (the rules and the text of
mate.py): a station with other rules, or a newer mate.py, computes it again and replaces it. A
database from before the verdicts table is filled lazily, the first time each verdict is asked for.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict
from pathlib import Path
from typing import Any

from . import mate
from .store import Store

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

    def of(self, mission_id: int) -> dict[str, Any]:
        """The verdict of a stored mission (computed and kept if this judge has not yet)."""
        stored = self.store.verdict(mission_id, self.judge)
        if stored is not None:
            return stored
        return self.judge_mission(mission_id)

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
