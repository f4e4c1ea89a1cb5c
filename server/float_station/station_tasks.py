"""The station's background loops, started with it and cancelled when it stops (station.py): the
STATUS poll, the journal flush, the embedded float-sim's watchdog and `serve --scenario`'s settings."""

from __future__ import annotations

import asyncio
import contextlib
from typing import TYPE_CHECKING

from . import scenario_setup
from .protocol import STATUS_REQUEST
from .serial_link import LinkDown
from .serial_writer import Priority

if TYPE_CHECKING:
    from .station import Station


async def poll_status(st: Station) -> None:
    """ESPB's STATUS, as an automatic command (it yields to every operator's line)."""
    while True:
        if st.link is not None and st.link.connected:
            with contextlib.suppress(LinkDown):
                await st.link.write_line(STATUS_REQUEST, Priority.AUTO)
        await asyncio.sleep(st.settings.status_poll_s)


async def flush_journal(st: Station) -> None:
    while True:
        await asyncio.sleep(st.settings.journal_flush_s)
        st.store.flush()


async def watch_sim(st: Station) -> None:
    """The embedded float-sim is part of the station: if it dies, say so and start it again."""
    assert st.sim is not None
    while True:
        await asyncio.sleep(0.5)
        proc = st.sim.proc
        if proc is None or proc.poll() is None:
            continue
        st.say(f"float-sim exited (rc {proc.returncode}); restarting")
        try:
            url = await asyncio.get_running_loop().run_in_executor(None, st.sim.start)
        except Exception as exc:  # noqa: BLE001 - keep watching; the message says what failed
            st.say(f"float-sim restart failed: {exc}")
            await asyncio.sleep(5)
            continue
        if st.link is not None:
            st.link.finder.secret = st.sim.secret  # a new run, a new secret
            st.link.finder.port = url


async def apply_scenario_setup(st: Station) -> None:
    """serve --scenario: the scenario's run.setup settings, as rehearse flies them (scenario_setup.py)."""
    lines, skipped = scenario_setup.settings_lines(list(st.settings.sim_setup))
    for line in skipped:
        st.say(f"the scenario's run.setup line {line} is skipped")
    await scenario_setup.apply(
        lines,
        lambda name, params: st._send_command(name, params, auto=True),  # noqa: SLF001 - the station's own
        st._float_ready,  # noqa: SLF001
        lambda: st.cycle.current is not None,
        st.say,
    )
