"""A download attempt that was not delivered is retried after a jittered pause, never a fixed one: a
fixed pause near a multiple of a periodic radio drop lands every retry in the drop (the cause of the
download-resume fault test's incomplete downloads)."""

from __future__ import annotations

import random

from float_station.downloads import retry_pause


def test_retry_pauses_spread_over_half_to_one_and_a_half_times_the_base() -> None:
    random.seed(13)
    pauses = [retry_pause(1.0) for _ in range(2000)]
    assert min(pauses) >= 0.5 and max(pauses) <= 1.5
    # Against a drop of 0.5 s every 1.5 s the phases of successive retries cover the whole period.
    phases = {int((sum(pauses[: k + 1]) % 1.5) / 0.25) for k in range(len(pauses))}
    assert phases == set(range(6))
    assert len({round(p, 3) for p in pauses}) > 500
