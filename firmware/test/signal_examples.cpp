// Prints one line of every machine signal the firmware emits, through the typed emitters of
// protocol/signals.h with every optional field present (and once with none), so the station's parser
// can be checked against them (tests/integration/test_signal_contract.py): the grammar and the
// field names are written once in C++ and once in Python, and this proves the two agree.
#include <cstdio>
#include <initializer_list>

#include "protocol/signals.h"

using namespace fs::protocol;

namespace {

void print(const char* text) {
  std::printf("%s\n", text);
}

}  // namespace

int main() {
  char out[kSignalLen];
  for (BusyState s : {BusyState::Booting, BusyState::AwaitingAck, BusyState::Executing}) {
    formatBusy(out, sizeof out, "CLEAR_SD", s, "GO");
    print(out);
  }
  formatBusy(out, sizeof out, "GO", BusyState::Booting, "");
  print(out);
  for (NotCommittedWhy w :
       {NotCommittedWhy::AckUndelivered, NotCommittedWhy::NoDeliveryReport, NotCommittedWhy::Superseded}) {
    formatNotCommitted(out, sizeof out, "TEST_FREQ", 65535, w);
    print(out);
  }
  for (SafeAction a : {SafeAction::SlowSink, SafeAction::Park, SafeAction::Surface}) {
    formatSafeAction(out, sizeof out, a, "bar02_stuck", 0.55f, true);
    print(out);
  }
  formatSafeAction(out, sizeof out, SafeAction::MotionBlocked, "boot_under_water", -1.0f, false);
  print(out);
  BenchBegin b;
  b.test = "PID_HOLD";
  b.dur_s = 600.0f;
  b.u = 1.0f;
  b.target_m = 5.0f;
  b.controller = "cascade";
  formatBenchBegin(out, sizeof out, b);
  print(out);
  b = BenchBegin{};
  b.test = "SYRINGE_SET";
  b.dur_s = 0.5f;
  formatBenchBegin(out, sizeof out, b);
  print(out);
  BenchSample s;
  s.t_ms = 4294967295u;
  s.depth_m = -1.5f;
  s.u = 0.0f;
  s.motor_pos = -2147483647 - 1;
  formatBenchSample(out, sizeof out, s);
  print(out);
  s = BenchSample{};
  formatBenchSample(out, sizeof out, s);
  print(out);
  for (BenchResult r : {BenchResult::Done, BenchResult::AbortedByStop, BenchResult::AbortedByTofGuard}) {
    formatBenchEnd(out, sizeof out, "PID_STEP", r);
    print(out);
  }
  formatJobBegin(out, sizeof out, "homing", JobCause::Boot, -1.0f, 26.8f);
  print(out);
  formatJobBegin(out, sizeof out, "homing", JobCause::Boot, 3600.0f, 26.8f);
  print(out);
  formatJobBegin(out, sizeof out, "homing", JobCause::Command, -1.0f, -1.0f);
  print(out);
  for (JobResult r : {JobResult::Done, JobResult::Failed, JobResult::Aborted}) {
    formatJobEnd(out, sizeof out, "homing", r);
    print(out);
  }
  formatPowerBegin(out, sizeof out, 60.0f, 0.9f, 2940, 1.0f);
  print(out);
  for (PowerMode m : {PowerMode::Waiting, PowerMode::Filling, PowerMode::Emptying}) {
    PowerFigures f;
    f.mode = m;
    f.mean_ma = 3199.9f;
    f.peak_ma = 3200.0f;
    f.mean_mv = 65535;
    f.min_mv = 0;
    f.n = 3000;
    f.dur_s = 60.0f;
    formatPowerMode(out, sizeof out, f);
    print(out);
  }
  for (PowerEnd e : {PowerEnd::Done, PowerEnd::AbortedByStop, PowerEnd::AbortedByTofGuard,
                     PowerEnd::AbortedByTimeout, PowerEnd::AbortedNoReading}) {
    formatPowerEnd(out, sizeof out, e);
    print(out);
  }
  return 0;
}
