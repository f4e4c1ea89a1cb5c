"""The float's own job (``SIG job``, the boot homing above all): shown as homing with its estimate,
never as "a command this station did not send"; ended by its end signal or the float turning idle."""

from __future__ import annotations

from fake_espb import FakeEspb
from harness import RunningStation, WsWatcher, of_type

BEGIN = "SIG job job=homing phase=begin cause=boot expect_s=26.9"
END = "SIG job job=homing phase=end result=done"


def test_without_the_signal_an_executing_float_is_flagged(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    espb.state = "EXECUTING_CMD"
    body = station.wait_status(lambda b: b["bridge"]["state"] == "EXECUTING_CMD", timeout=10)
    station.wait_status(lambda b: "did not send" in (b["consistency"]["reason"] or ""), timeout=10)
    assert body["float_job"] is None


def test_the_boot_homing_is_homing_not_a_foreign_command(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    espb.state = "EXECUTING_CMD"
    espb.send(BEGIN)
    sig = ws.wait_for(of_type("signal", sig="job"))
    assert (sig["job"], sig["phase"], sig["cause"], sig["expect_s"]) == ("homing", "begin", "boot", 26.9)
    body = station.wait_status(lambda b: b["bridge"]["state"] == "EXECUTING_CMD" and b["float_job"])
    assert body["consistency"]["consistent"], body["consistency"]
    assert body["float_job"]["job"] == "homing" and body["float_job"]["cause"] == "boot"
    assert body["float_job"]["expect_s"] == 26.9
    espb.send(END)
    espb.state = "CONNECTED"
    espb.send("FLOAT_IDLE")
    body = station.wait_status(lambda b: b["float_job"] is None and b["bridge"]["state"] == "CONNECTED")
    assert body["consistency"]["consistent"]


def test_a_stop_during_boot_leaves_no_end_signal_and_idle_ends_the_job(
    station: RunningStation, espb: FakeEspb
) -> None:
    espb.state = "EXECUTING_CMD"
    espb.send(BEGIN)
    station.wait_status(lambda b: b["float_job"] is not None)
    espb.state = "CONNECTED"
    espb.send("FLOAT_IDLE")
    station.wait_status(lambda b: b["float_job"] is None)


def test_a_job_signal_out_of_its_grammar_is_rejected_with_the_reason(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    espb.send("SIG job job=homing phase=middle")
    ev = ws.wait_for(of_type("rejected"))
    assert "phase=middle is not one of begin, running, end" in ev["reason"]
    espb.send("SIG job job=homing phase=begin cause=boot expect_s=nan")
    ev = ws.wait_for(of_type("rejected"), start=ws.index_of(ev) + 1)
    assert "expect_s=nan is not a finite decimal number" in ev["reason"]
    assert station.status()["float_job"] is None
