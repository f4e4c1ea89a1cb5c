"""A download's resume attempts cannot lock onto periodic radio interference.

The fault test under radio drops (0.5 s every 1.5 s of simulated time, at 40x) once gave up a download
after eight attempts: a fixed 1 s pause plus the 12 ms round trip was 27 drop periods exactly, so every
attempt after the first bad one met a drop too. Here attempts are scheduled against that same outage
pattern with the station's own pause."""

from __future__ import annotations

import random
from collections.abc import Callable

from float_station.download import retry_pause_s

PERIOD_S = 1.5 / 40  # one drop cycle of the fault test, in real seconds
DROP_S = 0.5 / 40
ROUND_TRIP_S = 0.0125  # send to "ERR link: ... not delivered"
ATTEMPTS = 8  # the station's default before it gives up


def _in_drop(t: float) -> bool:
    return (t % PERIOD_S) < DROP_S


def _gives_up(pause: Callable[[], float], first: float) -> bool:
    t = first
    for _ in range(ATTEMPTS):
        if not _in_drop(t):
            return False
        t += ROUND_TRIP_S + pause()
    return True


def test_a_fixed_pause_locks_onto_the_drops_and_gives_up() -> None:
    # The pattern the fix is for: 1 s + round trip is a whole number of drop periods.
    assert _gives_up(lambda: 1.0, first=0.001)


def test_the_station_pause_varies_and_stays_within_half_to_one_and_a_half_seconds() -> None:
    rng = random.Random(7)
    pauses = [retry_pause_s(rng) for _ in range(200)]
    assert all(0.5 <= p <= 1.5 for p in pauses)
    assert max(pauses) - min(pauses) > 0.5


def test_the_station_pause_reaches_the_float_between_drops() -> None:
    # Every start in a drop, 300 seeded downloads: none spends all its attempts inside drops.
    for seed in range(300):
        rng = random.Random(seed)
        assert not _gives_up(lambda r=rng: retry_pause_s(r), first=0.001 + (seed % 10) * 0.001), seed
