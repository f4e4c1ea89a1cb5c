"""The station's side of the float profile: read it (CONFIG_GET), apply the team's file (the commands
that differ, then CONFIG_GET to verify the hash), factory reset (CONFIG_RESET), the check before GO,
and the profile each GO flew with. Every command goes through the station's normal command cycle
(Station.send_command), one at a time, each waited for until the float is idle again.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import logging
import time
from typing import TYPE_CHECKING, Any

from .. import contract_gen
from ..errors import CommandBusy, NoReply, StationError
from .document import Profile, describe_differences, differences, parse
from .frames import check_frames, fits_type
from .schema import BY_NAME, FIELDS, ProfileError, check
from .store import ProfileStore

if TYPE_CHECKING:
    from ..station import Station

log = logging.getLogger(__name__)

PROFILE_PART = "float_profile"
PROFILE_END = "float_profile_end"
IDLE_TIMEOUT_S = 10.0  # an instant command is idle again well within this
READ_TIMEOUT_S = 10.0  # CONFIG_GET's packets (a few radio frames) after its ACK


class ProfileMismatch(StationError):
    """GO refused: the float's profile is not the one the station expects."""

    status_code = 409


class CompanyPlaceholder(StationError):
    """GO refused: the float still carries the placeholder company number (MATE's example, EX01)."""

    status_code = 409


# MATE's example number and the float's factory default: a float still carrying it is not a team's.
PLACEHOLDER_COMPANY = str(contract_gen.MATE["company_number"])


class ProfileRefused(StationError):
    """A profile file or value the station refuses (the reason names the field and what is valid)."""

    status_code = 422


class FloatReport:
    """The float's profile as CONFIG_GET answered it."""

    def __init__(self, values: dict[str, Any], end: dict[str, Any], read_at: float) -> None:
        self.values = values
        self.hash = str(end.get("hash", ""))
        self.source = str(end.get("source", ""))
        self.experiment = bool(end.get("experiment", False))
        self.read_at = read_at
        self.profile = Profile(values)

    def as_json(self) -> dict[str, Any]:
        return {
            "hash": self.hash,
            "source": self.source,
            "experiment": self.experiment,
            "read_at": self.read_at,
            "fields": self.values,
        }


def report_from_packets(parts: list[dict[str, Any]], end: dict[str, Any], read_at: float) -> FloatReport:
    """CONFIG_GET's packets as a FloatReport; NoReply (502-ish) when they do not make one profile."""
    check_frames(parts, end)
    got: dict[str, Any] = {}
    for p in sorted(parts, key=lambda p: int(p.get("part", 0))):
        fields = p.get("fields")
        if isinstance(fields, dict):
            got.update(fields)
    unknown = sorted(set(got) - set(BY_NAME))
    missing = [f.name for f in FIELDS if f.name not in got]
    if unknown or missing or end.get("fields") != len(got):
        raise NoReply(
            "CONFIG_GET's answer is not a whole profile this station knows: "
            + (f"unknown fields {', '.join(unknown[:5])} (a newer firmware?); " if unknown else "")
            + (f"missing {', '.join(missing[:5])}; " if missing else "")
            + f"{len(got)} fields received, the end packet says {end.get('fields')}"
        )
    values = {}
    for f in FIELDS:
        v = got[f.name]
        if not fits_type(f, v):  # a corrupted frame or a hostile ESPB: no profile to hash or compare
            raise NoReply(
                f"CONFIG_GET's answer is not a profile this station can read: {f.name} = "
                f"{json.dumps(v)[:40]} is not {'text' if f.type == 'text' else 'a number'}"
            )
        try:
            values[f.name] = check(f, v)
        except ProfileError:
            values[f.name] = v  # what the float holds, even if this station would not set it
    return FloatReport(values, end, read_at)


class FloatProfiles:
    def __init__(self, station: Station) -> None:
        self.station = station
        self.store = ProfileStore(station.settings.db_path)
        self.float: FloatReport | None = None  # the last CONFIG_GET answer
        self.read_error: str | None = None  # why the last read failed
        self._lock = asyncio.Lock()  # one profile operation at a time (apply is several commands)
        if station.settings.float_profile_file is not None:
            self.set_expected_file(station.settings.float_profile_file.read_text(encoding="utf-8"))

    def close(self) -> None:
        self.store.close()

    # ---- state ------------------------------------------------------------------------------------

    def status_hash(self) -> str | None:
        """The hash in ESPB's STATUS line (`` | CFG <hash>``); None from an older ESPB."""
        b = self.station.bridge
        return b.config_hash if b is not None else None

    def expected(self) -> tuple[Profile | None, str | None]:
        return self.store.expected()

    def state(self) -> dict[str, Any]:
        expected, expected_error = self.expected()
        f = self.float
        diffs = differences(f.values, expected.values) if f and expected else []
        status_hash = self.status_hash()
        return {
            "float": f.as_json() if f else None,
            "read_error": self.read_error,
            "status_hash": status_hash,
            "float_copy_current": f is not None and status_hash is not None and status_hash == f.hash,
            "expected": None
            if expected is None
            else {**expected.as_json(), "path": str(self.store.expected_path)},
            "expected_error": expected_error,
            "matches": None if f is None or expected is None else f.hash == expected.hash and not diffs,
            "differences": diffs,
        }

    # ---- commands ---------------------------------------------------------------------------------

    async def _run(self, name: str, params: dict[str, Any] | None = None) -> dict[str, Any]:
        """One command through the cycle, then wait until the float is idle again."""
        reply = await self.station.send_command(name, params or {})
        cur = self.station.cycle.current
        if cur is not None and cur.spec.name == name:
            try:
                await asyncio.wait_for(asyncio.shield(cur.finished), IDLE_TIMEOUT_S)
            except TimeoutError as exc:
                raise NoReply(f"{name} still executing after {IDLE_TIMEOUT_S:g} s") from exc
        return reply

    async def read(self) -> FloatReport:
        """CONFIG_GET: the float's whole profile and its hash."""
        async with self._lock:
            return await self._read()

    async def _read(self) -> FloatReport:
        hub = self.station.hub
        sub = hub.subscribe(operator=True)  # the packets as they are dispatched; subscribed before sending
        stops = self.station.stops_sent
        try:
            await self._run("CONFIG_GET")
            parts: list[dict[str, Any]] = []
            deadline = time.monotonic() + READ_TIMEOUT_S
            while True:
                left = deadline - time.monotonic()
                if left <= 0:
                    raise NoReply(
                        "CONFIG_GET was acknowledged but its profile did not arrive within "
                        f"{READ_TIMEOUT_S:g} s"
                    )
                try:
                    text = await asyncio.wait_for(sub.queue.get(), left)
                except TimeoutError:
                    continue
                if self.station.stops_sent != stops:  # STOP's own event woke this: nothing waits on
                    raise CommandBusy("STOP was sent while the station read the float's profile (CONFIG_GET)")
                ev = json.loads(text)
                if ev.get("type") != "packet":
                    continue
                packet = ev.get("packet") or {}
                if packet.get("type") == PROFILE_PART:
                    parts.append(packet)
                elif packet.get("type") == PROFILE_END:
                    report = report_from_packets(parts, packet, time.time())
                    break
        except StationError as exc:
            self.read_error = exc.detail
            raise
        finally:
            hub.unsubscribe(sub)
        computed = report.profile.hash
        if computed != report.hash:
            log.warning("CONFIG_GET hash %s, values hash to %s", report.hash, computed)
        self.float, self.read_error = report, None
        return report

    def plan(self, target: Profile, have: dict[str, Any]) -> list[tuple[str, dict[str, Any]]]:
        """The commands that take the float from ``have`` to ``target``: one per differing field, and
        one PROFILE_SET for all of its fields when any of them differs."""
        diffs = {d["name"] for d in differences(have, target.values)}
        cmds: list[tuple[str, dict[str, Any]]] = []
        profile_set: dict[str, Any] = {}
        for f in FIELDS:
            if f.set_by.startswith("PROFILE_SET."):
                profile_set[f.set_by.split(".", 1)[1]] = target.values[f.name]
        if any(BY_NAME[n].set_by.startswith("PROFILE_SET.") for n in diffs):
            cmds.append(("PROFILE_SET", profile_set))
        for f in FIELDS:
            if f.name not in diffs or f.set_by.startswith("PROFILE_SET."):
                continue
            v = target.values[f.name]
            if f.set_by == "COMPANY_SET":
                cmds.append(("COMPANY_SET", {"company": v}))
            elif f.set_by == "SURFACE_OFFSET":
                cmds.append(("SURFACE_OFFSET", {"m": v}))
            elif f.set_by == "CONTROLLER_SET":
                cmds.append(("CONTROLLER_SET", {"name": v}))
            elif f.set_by in ("CASCADE_SET", "CONFIG_SET"):
                cmds.append((f.set_by, {"name": f.name, "value": float(v)}))
            else:
                raise ProfileRefused(
                    f"{f.name}: the station does not know how to set it ({f.set_by})", field=f.name
                )
        return cmds

    async def apply(self, target: Profile) -> dict[str, Any]:
        """Send the commands that differ, read the profile back and verify its hash; on success the
        file is the profile the station expects from now on."""
        async with self._lock:
            stops = self.station.stops_sent
            before = await self._read()
            cmds = self.plan(target, before.values)
            sent: list[dict[str, Any]] = []
            for name, params in cmds:
                if self.station.stops_sent != stops:  # the operator's STOP ends the apply
                    raise CommandBusy(
                        f"apply ended by STOP before {name} ({len(sent)} of {len(cmds)} commands sent; "
                        + (
                            "the float's profile is now partly changed: read it with POST /api/v1/float/read)"
                            if sent
                            else "nothing of the file reached the float)"
                        ),
                        sent=sent,
                    )
                try:
                    r = await self._run(name, params)
                except StationError as exc:
                    raise type(exc)(
                        f"apply stopped at {name}: {exc.detail} ({len(sent)} of {len(cmds)} commands sent; "
                        "the float's profile is now partly changed: read it with "
                        "POST /api/v1/float/read)",
                        sent=sent,
                        **exc.extra,
                    ) from exc
                sent.append({"command": name, "line": r.get("line"), "ack": r.get("ack")})
            after = await self._read()
            left = differences(after.values, target.values)
            verified = after.hash == target.hash and not left
            if verified:
                self.store.set_expected(
                    Profile(dict(target.values), venue=target.venue, comment=target.comment)
                )
            self._log(
                f"float profile applied ({len(cmds)} commands): hash {after.hash}"
                + (
                    ", verified"
                    if verified
                    else f", NOT the file's {target.hash}: "
                    + describe_differences(left, "float", "in the file")
                )
            )
            return {
                "sent": sent,
                "verified": verified,
                "hash": after.hash,
                "file_hash": target.hash,
                "remaining": left,
                "expected_saved": verified,
                "float": after.as_json(),
            }

    async def factory_reset(self) -> dict[str, Any]:
        async with self._lock:
            r = await self._run("CONFIG_RESET")
            after = await self._read()
            self._log(f"float profile reset to the factory defaults (hash {after.hash})")
            return {"ack": r.get("ack"), "float": after.as_json()}

    async def adopt_float(self, note: str) -> FloatReport:
        """After a change the team made on purpose (the fit's Apply): the float's profile, read back,
        becomes the one the station expects."""
        async with self._lock:
            after = await self._read()
            if not after.experiment:
                self.store.set_expected(Profile(dict(after.values), comment=note))
            return after

    def set_expected_file(self, text: str) -> Profile:
        """``serve --float-profile FILE``: the team's file becomes the expected profile (checked first)."""
        profile = parse(text)
        self.store.set_expected(profile)
        return profile

    # ---- GO -------------------------------------------------------------------------------------

    async def before_go(self, force: bool, force_company: bool = False) -> dict[str, Any]:
        """Called right before GO, ahead of the automatic TIME_SYNC (which stays the last line before
        it). Reads the float's profile unless the copy held matches STATUS's hash; refuses GO (409,
        naming the fields) when it is not the expected one, unless ``force``, and while the float's
        company number is the placeholder, unless ``force_company``. Returns what to record once GO
        is accepted."""
        async with self._lock:
            f = self.float
            if f is not None:
                # The copy is trusted only if ESPB's STATUS hash, asked for now, is its hash.
                with contextlib.suppress(StationError):
                    await self.station.refresh_status()
            status_hash = self.status_hash()
            if f is None or status_hash is None or status_hash != f.hash:
                try:
                    f = await self._read()
                except StationError as exc:
                    f = None
                    self._log(f"could not read the float's profile before GO: {exc.detail}")
            expected, expected_error = self.expected()
            diffs = differences(f.values, expected.values) if f and expected else []
            problem = None
            if expected is not None and f is None:
                problem = (
                    f"the float's profile could not be read ({self.read_error}), so it cannot be "
                    f"checked against the expected one ({expected.hash})"
                )
            elif expected is not None and f is not None and (diffs or f.hash != expected.hash):
                what = describe_differences(diffs) if diffs else f"hash {f.hash}, expected {expected.hash}"
                problem = (
                    f"the float's profile (hash {f.hash}) is not the one this station expects "
                    f"({expected.hash}): {what}"
                )
            elif expected_error is not None:
                problem = f"the station's expected profile cannot be read: {expected_error}"
            if problem is not None and not force:
                raise ProfileMismatch(
                    f"GO refused: {problem}. Apply the team's file (float-station float apply FILE, or the "
                    "Float panel), or send GO with force_profile=true to fly the float as it is",
                    differences=diffs,
                    float_hash=f.hash if f else None,
                    expected_hash=expected.hash if expected else None,
                )
            if problem is not None:
                self._log(f"GO forced despite: {problem}")
            self._check_company(f, force_company)
            return {
                "hash_": f.hash if f else None,
                "profile": f.as_json() if f else None,
                "expected_hash": expected.hash if expected else None,
                "forced": problem is not None,
                "differences": diffs,
            }

    def _check_company(self, f: FloatReport | None, force: bool) -> None:
        """Every packet carries the company number and the judges take only their team's: GO with the
        placeholder would fly a mission no judge can credit. Unknown (profile not read): not refused."""
        company = f.values.get("company") if f is not None else None
        if company != PLACEHOLDER_COMPANY:
            return
        if force:
            self._log(f"GO forced with the placeholder company number {PLACEHOLDER_COMPANY}")
            return
        raise CompanyPlaceholder(
            f"GO refused: the float's company number is still the placeholder {PLACEHOLDER_COMPANY}, "
            "and every packet carries it. Set the team's number first: COMPANY_SET <number> (the "
            "dashboard's pre-GO checklist or More commands > Mission; float-station send COMPANY_SET "
            "company=<number>), or the company field of the team's profile file and Apply. A rehearsal "
            "may fly it anyway with force_company=true",
            company=company,
        )

    def flown(self, record: dict[str, Any]) -> None:
        """GO was accepted: keep the profile it flies with."""
        self.store.record_go(**record)

    def for_mission(self, mission: dict[str, Any]) -> dict[str, Any] | None:
        return self.store.for_mission(
            float(mission.get("started_at") or 0.0), mission.get("predescent_live_at")
        )

    def _log(self, text: str) -> None:
        self.station.say(text)  # journaled in the station's log
