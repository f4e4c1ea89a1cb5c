"""``serve --scenario FILE``: the scenario's ``run.setup`` configures the embedded float-sim's float, as
``rehearse`` and ``float-sim run`` fly it (a fit's scenario carries the team's configuration and the
tuned controller there: CASCADE_SET kb_mps2 ..., CONFIG_SET ..., PROFILE_SET ...).

The lines are checked against the command table when the station starts (a bad one is refused then,
naming it); once the float is first idle with the radio up, the station sends each through its own
command path (journaled, at the station's own priority, so an operator's command and STOP come first)
and waits for the float to be idle again. Only instant commands (settings) are sent: a bench job or GO
in ``run.setup`` belongs to a headless run, and is named and skipped."""

from __future__ import annotations

import asyncio
import logging
from collections.abc import Awaitable, Callable
from typing import Any

from .errors import CommandBusy, StationError
from .protocol import COMMANDS_BY_NAME, ParamError, command_line

log = logging.getLogger(__name__)
IDLE_TIMEOUT_S = 10.0
BUSY_ATTEMPTS = 5  # a line refused as busy (another command of the station's own) is sent again


class SetupError(ValueError):
    """A run.setup line that is no command of the table; says which and why."""


def parse(line: str) -> tuple[str, dict[str, Any]]:
    """``"CASCADE_SET kb_mps2 0.061"`` as (name, params), checked as the command route checks them."""
    words = line.split()
    if not words:
        raise SetupError("an empty line")
    spec = COMMANDS_BY_NAME.get(words[0])
    if spec is None:
        raise SetupError(f"{line!r}: {words[0]} is no command of the table")
    if len(words) - 1 != len(spec.params):
        names = " ".join(p.name for p in spec.params) or "no parameters"
        raise SetupError(f"{line!r}: {spec.name} takes {names}")
    params: dict[str, Any] = {}
    for p, word in zip(spec.params, words[1:], strict=True):
        if p.kind == "text":
            params[p.name] = word
            continue
        try:
            params[p.name] = int(word) if p.kind in ("i32", "u16", "u64") else float(word)
        except ValueError as exc:
            raise SetupError(f"{line!r}: {p.name} {word!r} is not a number") from exc
    try:
        command_line(spec, params)
    except ParamError as exc:
        raise SetupError(f"{line!r}: {exc}") from exc
    return spec.name, params


def settings_lines(setup: list[Any]) -> tuple[list[tuple[str, dict[str, Any]]], list[str]]:
    """(the instant commands to send, the lines skipped with why); SetupError for a bad line."""
    send: list[tuple[str, dict[str, Any]]] = []
    skipped: list[str] = []
    for line in setup:
        if not isinstance(line, str):
            raise SetupError(f"{line!r}: run.setup holds command lines (strings)")
        name, params = parse(line)
        if COMMANDS_BY_NAME[name].runs != "instant":
            skipped.append(f"{line} (a {COMMANDS_BY_NAME[name].runs}: only settings are applied by serve)")
            continue
        send.append((name, params))
    return send, skipped


async def apply(
    lines: list[tuple[str, dict[str, Any]]],
    send: Callable[[str, dict[str, Any]], Awaitable[dict[str, Any]]],
    ready: Callable[[], bool],
    busy: Callable[[], bool],
    note: Callable[[str], None],
) -> int:
    """Waits until the float is ready, then sends each line; the number sent (a refused one is noted)."""
    sent = 0
    loop = asyncio.get_running_loop()
    for name, params in lines:
        for attempt in range(1, BUSY_ATTEMPTS + 1):
            while not ready():  # idle, radio up, nothing in flight (the station's own TIME_SYNC too)
                await asyncio.sleep(0.2)
            try:
                await send(name, params)
                sent += 1
                break
            except CommandBusy:
                if attempt == BUSY_ATTEMPTS:
                    note(f"run.setup line {name} {params} not applied: the float stayed busy")
            except StationError as exc:
                note(f"the scenario's run.setup line {name} {params} was not applied: {exc.detail}")
                break
        deadline = loop.time() + IDLE_TIMEOUT_S
        while busy() and loop.time() < deadline:
            await asyncio.sleep(0.05)
    note(f"the scenario's run.setup applied: {sent} of {len(lines)} setting(s) sent to the float")
    return sent
