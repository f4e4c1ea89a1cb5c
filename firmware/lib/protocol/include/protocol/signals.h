// Machine signals: facts another machine acts on (the station's command cycle, the dashboard's bench
// chart, the fault benches), sent as data with a fixed grammar beside the human "# ..." log line.
// ESPA prints each on its console and sends it as a ReplyKind::Signal frame; ESPB prints the text
// verbatim (and prints its own). The station parses them by type (server/float_station/signals.py).
//
//   line   := "SIG" SP type *(SP key "=" value)          at most kSignalLen - 1 characters
//   type   := [a-z][a-z0-9_]*                            one of the types below
//   key    := [a-z][a-z0-9_]*                            each key at most once
//   value  := 1..kSignalValueLen of A-Z a-z 0-9 _ . + -  numbers are finite decimals; a value the
//                                                        emitter has not (a NaN depth) is left out
//
//   SIG busy cmd=NAME state=booting|awaiting_ack|executing job=NAME
//       ESPA ignored command NAME (it runs one at a time); job: what it is busy with
//   SIG not_committed cmd=NAME seq=N why=ack_undelivered|no_delivery_report|superseded
//       command NAME (seq N) was not run although its ACK may have been printed
//   SIG safe_action action=slow_sink|park|surface|motion_blocked cause=TOKEN [u=F] moved=0|1
//       ESPA moved the syringe (or could not) on its own to keep the float safe
//   SIG bench_begin test=SYRINGE_SET|PID_HOLD|PID_STEP dur_s=F [u=F] [target_m=F] [controller=NAME]
//   SIG bench_sample t_ms=N [depth_m=F] [u=F] motor_pos=N
//       one sample every 100 or 200 ms (the target is bench_begin's: a sample stays short, the UART
//       carries ten a second beside everything else)
//   SIG bench_end test=NAME result=done|aborted [cause=stop|tof_guard]
//   SIG job job=homing phase=begin|running cause=boot|command [elapsed_s=F] [expect_s=F]
//   SIG job job=homing phase=end result=done|failed|aborted
//       a job ESPA runs on its own or for a command (the boot homing above all: the station shows it
//       as homing, with expect_s as its upper estimate, never as a command it did not send); repeated
//       as phase=running every second, so a station that connects mid-job learns it too
//   SIG power_begin wait_s=F stroke_u=F speed_hz=N u=F
//       POWER_TEST began (docs/power.md): waiting wait_s, then the syringe over stroke_u and back at
//       the mission speed speed_hz (full steps/s), from and back to u
//   SIG power mode=waiting|filling|emptying mean_ma=F peak_ma=F mean_mv=N min_mv=N n=N dur_s=F
//       one mode's figures from n INA219 samples over dur_s: current mean and peak, battery voltage
//       mean and lowest (filling: u rises, the syringes draw water in; emptying: u falls)
//   SIG power_end result=done|aborted [cause=stop|tof_guard|timeout|no_reading]
#pragma once

#include <cstddef>
#include <cstdint>

#include "contract_gen.h"

namespace fs::protocol {

// The grammar's limits and the choices below are the contract's ('signals', contract_gen.h).
inline constexpr const char* kSignalPrefix = sig::kPrefix;
inline constexpr size_t kSignalLen = sig::kMaxLen + 1;     // buffer size, with the NUL
inline constexpr size_t kSignalValueLen = sig::kValueLen;  // characters of one value

// Builds one signal line in a caller's buffer. A value character outside the grammar becomes '_';
// a non-finite number is left out (missing, never "nan"); a field that does not fit is left out and
// ok() turns false, so the line is always grammatical.
class SignalWriter {
 public:
  SignalWriter(char* out, size_t cap, const char* type);
  SignalWriter& token(const char* key, const char* value);
  SignalWriter& number(const char* key, double value, int decimals);
  SignalWriter& integer(const char* key, long long value);
  bool ok() const { return ok_; }
  const char* text() const { return out_; }

 private:
  void append(const char* key, const char* value);
  char* out_;
  size_t cap_;
  size_t len_ = 0;
  bool ok_ = true;
};

// The one grammar check (ESPB before printing an ESPA frame, the emitters' tests): true when `text`
// is a whole signal line; otherwise false and `err` says what is wrong.
bool checkSignal(const char* text, char* err, size_t cap);

using sig::BusyState;
using sig::JobCause;
using sig::JobResult;
using sig::NotCommittedWhy;
using sig::PowerMode;
using sig::SafeAction;
// bench_end's and power_end's result with its cause (one value: a cause goes only with "aborted").
enum class BenchResult : uint8_t { Done, AbortedByStop, AbortedByTofGuard };

const char* busyStateName(BusyState s);
const char* notCommittedWhyName(NotCommittedWhy w);
const char* safeActionName(SafeAction a);

// The typed emitters: each writes one whole line into out (cap >= kSignalLen fits every one).
void formatBusy(char* out, size_t cap, const char* cmd, BusyState state, const char* job);
void formatNotCommitted(char* out, size_t cap, const char* cmd, uint16_t seq, NotCommittedWhy why);
// u < 0: no syringe target (motion blocked).
void formatSafeAction(char* out, size_t cap, SafeAction action, const char* cause, float u, bool moved);

struct BenchBegin {
  const char* test = "";
  float dur_s = 0.0f;
  float u = -1.0f;         // SYRINGE_SET's target (< 0: none)
  float target_m = -1.0f;  // PID_*'s depth target (< 0: none)
  const char* controller = nullptr;
};
void formatBenchBegin(char* out, size_t cap, const BenchBegin& b);

struct BenchSample {
  uint32_t t_ms = 0;
  float depth_m = 0.0f;  // bottom reference; NaN: no reading (left out)
  float u = -1.0f;       // the controller's syringe command (< 0: none, SYRINGE_SET)
  int32_t motor_pos = 0;
};
void formatBenchSample(char* out, size_t cap, const BenchSample& s);
void formatBenchEnd(char* out, size_t cap, const char* test, BenchResult result);
// elapsed_s < 0: the job begins now (phase=begin); otherwise it has run that long (phase=running).
// expect_s < 0 or non-finite: no estimate (left out).
void formatJobBegin(char* out, size_t cap, const char* job, JobCause cause, float elapsed_s, float expect_s);
void formatJobEnd(char* out, size_t cap, const char* job, JobResult result);

enum class PowerEnd : uint8_t { Done, AbortedByStop, AbortedByTofGuard, AbortedByTimeout, AbortedNoReading };
const char* powerModeName(PowerMode m);

struct PowerFigures {
  PowerMode mode = PowerMode::Waiting;
  float mean_ma = 0.0f;
  float peak_ma = 0.0f;
  uint16_t mean_mv = 0;
  uint16_t min_mv = 0;
  uint32_t n = 0;
  float dur_s = 0.0f;
};
void formatPowerBegin(char* out, size_t cap, float wait_s, float stroke_u, uint32_t speed_hz, float u);
void formatPowerMode(char* out, size_t cap, const PowerFigures& f);
void formatPowerEnd(char* out, size_t cap, PowerEnd end);

}  // namespace fs::protocol
