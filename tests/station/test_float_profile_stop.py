"""STOP first against the station's own command sequences: the checks before GO (CONFIG_GET, STATUS,
TIME_SYNC, issue 21), a profile apply's setters and the fit's test plan. A STOP the operator sends
meanwhile goes out at once, and nothing of the sequence, above all no GO, is sent after it."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import httpx
import pytest
from fake_espb import Behaviour, FakeEspb
from harness import RunningStation, make_settings, run_station

from float_station.cycle import Phase
from float_station.profiles import service
from float_station.protocol import COMMANDS_BY_NAME


def _until(pred: object, timeout: float = 5.0) -> None:
    deadline = time.monotonic() + timeout
    while not pred():  # type: ignore[operator]
        assert time.monotonic() < deadline, "never happened"
        time.sleep(0.01)


def _go_in_background(st: RunningStation) -> tuple[threading.Thread, dict[str, httpx.Response]]:
    go: dict[str, httpx.Response] = {}
    t = threading.Thread(target=lambda: go.update(r=st.http.post("/commands/GO")))
    t.start()
    return t, go


def _apply_in_background(st: RunningStation, file: str) -> tuple[threading.Thread, dict[str, httpx.Response]]:
    """A confirmed POST /float/apply of ``file`` on a thread of its own, so the test can STOP meanwhile."""
    result: dict[str, httpx.Response] = {}
    t = threading.Thread(
        target=lambda: result.update(r=st.http.post("/float/apply", params={"confirm": "true"}, content=file))
    )
    t.start()
    return t, result


@pytest.mark.parametrize("when", ["config_get executing", "config_get done, profile awaited"])
def test_stop_during_the_profile_check_before_go_goes_at_once_and_the_go_never_follows(
    tmp_path: Path, espb: FakeEspb, monkeypatch: pytest.MonkeyPatch, when: str
) -> None:
    # CONFIG_GET is acknowledged but its profile never arrives (lost radio frames), so the check
    # before GO waits for it.
    monkeypatch.setattr(service, "READ_TIMEOUT_S", 60.0)  # the GO must not wait for it after STOP
    espb.behaviour["CONFIG_GET"] = Behaviour(ack=COMMANDS_BY_NAME["CONFIG_GET"].ack, exec_s=0.3)
    with run_station(make_settings(tmp_path, espb.url)) as st:
        st.wait_linked()
        t, go = _go_in_background(st)
        espb.wait_received(lambda line: line == "CONFIG_GET")
        if when != "config_get executing":
            cycle = st.station.cycle
            _until(lambda: cycle.current is None or cycle.current.phase is Phase.DONE)
        stop = st.http.post("/commands/STOP")
        assert stop.status_code == 200, stop.text
        # (had STOP waited for the check, it would have outlasted the client's 30 s for the 60 s read)
        t.join(15)
        assert not t.is_alive()  # the GO answered without waiting out the read
        r = go["r"]
        assert r.status_code == 409, r.text
        assert "STOP" in r.json()["detail"] and "GO was not sent" in r.json()["detail"]
        assert "GO" not in espb.received  # the operator's STOP is the last word


def test_stop_during_an_apply_ends_it_and_no_setter_follows_the_stop(tmp_path: Path, espb: FakeEspb) -> None:
    from profile_float import ProfileFloat  # noqa: PLC0415
    from test_float_profile_station import sent_setters, team_file  # noqa: PLC0415

    pf = ProfileFloat(espb)
    scripted = espb._on_line
    slow: list[str] = []

    def profile_arrives_late(line: str) -> None:
        # apply's first CONFIG_GET: acknowledged and idle at once, its profile 1 s later
        if line == "CONFIG_GET" and not slow:
            slow.append(line)
            espb.next_behaviours.setdefault(line, []).append(Behaviour(ack=COMMANDS_BY_NAME[line].ack))
            pf._orig_on_line(line)
            lines = pf.config_lines()
            threading.Timer(1.0, lambda: [espb.send(x) for x in lines]).start()
            return
        scripted(line)

    espb._on_line = profile_arrives_late  # type: ignore[method-assign]
    with run_station(make_settings(tmp_path, espb.url)) as st:
        st.wait_linked()
        t, result = _apply_in_background(st, team_file())
        espb.wait_received(lambda line: line == "CONFIG_GET")
        cycle = st.station.cycle
        _until(lambda: cycle.current is None or cycle.current.phase is Phase.DONE)
        stop = st.http.post("/commands/STOP")
        assert stop.status_code == 200, stop.text
        t.join(20)
        r = result["r"]
        assert sent_setters(espb) == []  # STOP is the last word: no setter after it
        assert r.status_code == 409 and "STOP" in r.json()["detail"], r.text
        assert "STOP was sent while the station read the float's profile" in r.json()["detail"]


def test_stop_during_the_fit_plans_setters_ends_the_plan_before_its_go(
    tmp_path: Path, espb: FakeEspb
) -> None:
    espb.behaviour["PROFILE_SET"] = Behaviour(exec_s=0.5)  # the plan's first setter keeps the float busy
    espb.behaviour["STOP"] = Behaviour(exec_s=0.0)  # and the STOP is over at once
    with run_station(make_settings(tmp_path, espb.url)) as st:
        st.wait_linked()
        result: dict[str, httpx.Response] = {}
        t = threading.Thread(target=lambda: result.update(r=st.http.post("/fit/plan")))
        t.start()
        espb.wait_received(lambda line: line.startswith("PROFILE_SET"))
        assert st.http.post("/commands/STOP").status_code == 200
        t.join(20)
        at_stop = espb.received.index("STOP")
        assert "GO" not in espb.received[at_stop:]  # the plan's mission never starts after the STOP
        r = result["r"]
        assert r.status_code == 409 and "STOP" in r.json()["detail"], r.text


def test_stop_between_an_applys_setters_ends_it_saying_what_reached_the_float(
    tmp_path: Path, espb: FakeEspb
) -> None:
    from profile_float import ProfileFloat  # noqa: PLC0415
    from test_float_profile_station import sent_setters, team_file  # noqa: PLC0415

    ProfileFloat(espb)
    espb.behaviour["CASCADE_SET"] = Behaviour(exec_s=0.5)  # each setter keeps the float busy a while
    espb.behaviour["STOP"] = Behaviour(exec_s=0.0)  # and the STOP is over at once
    with run_station(make_settings(tmp_path, espb.url)) as st:
        st.wait_linked()
        t, result = _apply_in_background(st, team_file())
        espb.wait_received(lambda line: line.startswith("CASCADE_SET"))
        # STOP between two setters: once the first CASCADE_SET is acknowledged and running (a STOP
        # before its ACK preempts it instead, a loaded machine's timing, tested elsewhere).
        cycle = st.station.cycle
        _until(
            lambda: (
                (c := cycle.current) is not None
                and c.spec.name == "CASCADE_SET"
                and c.phase is Phase.EXECUTING
            )
        )
        assert st.http.post("/commands/STOP").status_code == 200
        t.join(20)
        at_stop = espb.received.index("STOP")
        assert [x for x in espb.received[at_stop:] if x in sent_setters(espb)] == []
        r = result["r"]
        assert r.status_code == 409, r.text
        detail = r.json()["detail"]
        assert "apply ended by STOP" in detail and "partly changed" in detail, detail
        assert [s["command"] for s in r.json()["sent"]] == ["COMPANY_SET", "CASCADE_SET"]
