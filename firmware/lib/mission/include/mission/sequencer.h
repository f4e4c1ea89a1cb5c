// The MATE Task 4.1 mission as a pure state machine over depth samples: it decides the phase, the
// depth target, the hold timing, the judge packets and the phase outcomes; the caller runs the
// depth controller and writes the rows it emits. Fed with scripted depth traces in the tests.
//
// For each profile k = 1..count:
//   descent      target: deep_bottom_m (bottom of the float). Enters the deep hold on the first
//                valid sample inside deep_bottom_m +/- (tolerance_m - band_margin_m).
//   deep hold    continuous in-band timer from that sample (t = 0). Judge rows at t = 0, P, 2P, ...
//                (P = judge period, 5 s); after the row at t = hold_s (7 rows for 30 s / 5 s) the hold
//                is complete. A valid sample outside the band restarts the search (event row); the
//                judge cadence restarts with the next entry, so the 7 rows of a completed hold are
//                sequential and all in band.
//   ascent       target: shallow_top_m (top of the float) -> the same hold rule on the top depth.
// descent_timeout_s covers descent + deep hold, ascent_timeout_s ascent + shallow hold. A timeout is
// not a failure: its outcome (never_in_band or hold_incomplete with the longest in-band time) is
// logged as an event row and the next phase starts, as in the seed. After the last profile the
// float holds its top at surface_offset_m for surface_wait_s (recovery), then the mission is done.
// Outside holds, judge rows follow the judge period from each phase start, and sample rows are
// written every sample period throughout (the CSV's 1 Hz record).
#pragma once

#include <cstdint>

#include "contract_gen.h"

namespace fs::mission {

struct Plan {
  int count = mate::kProfiles;
  float deep_bottom_m = static_cast<float>(mate::kDeepTargetBottomM);
  float shallow_top_m = static_cast<float>(mate::kShallowTargetTopM);
  float tolerance_m = static_cast<float>(mate::kToleranceM);
  // The hold counts only inside tolerance - margin: packets carry depths rounded to 1 cm and the
  // judges read them with their own rounding, so a packet on the band's edge (2.17 m) must not be
  // what a hold rests on.
  float band_margin_m = 0.02f;
  // A hold starts only once the float is within capture_m of the target, not when it crosses the
  // band edge still closing in: the 30 s window then shows a settled float (a few cm), and the 7
  // judge packets sit well inside the band. It continues while inside tolerance - margin.
  float capture_m = 0.06f;
  float hold_s = static_cast<float>(mate::kHoldS);
  float descent_timeout_s = 180.0f;
  float ascent_timeout_s = 120.0f;
  float surface_offset_m = 0.10f;
  float surface_wait_s = 30.0f;
  uint32_t judge_period_ms = mate::kPacketPeriodMs;
  uint32_t sample_period_ms = 1000;
  float float_length_m = 0.60f;  // top <-> bottom
};

enum class Phase : uint8_t { Idle, Descent, DeepHold, Ascent, ShallowHold, SurfaceWait, Done, Aborted };
// The contract's labels: descending, hold_deep, ascending, hold_shallow, surface_wait, ...
const char* phaseLabel(Phase p);

enum class HoldOutcome : uint8_t { Pending, Held, NeverInBand, HoldIncomplete, Aborted };
const char* outcomeName(HoldOutcome o);

struct Sample {
  bool valid = false;
  float pressure_kpa = 0;
  float sensor_m = 0;
  float top_m = 0;
  float bottom_m = 0;
  float syringe_u = 0;
};

enum class RowKind : uint8_t { Judge, Sample, Event };

struct Row {
  RowKind kind = RowKind::Sample;
  uint16_t profile = 0;
  float time_s = 0;        // mission time
  const char* phase = "";  // phase label or event text
  float depth_m = 0;       // judge depth: bottom in descent/deep hold, top otherwise
  Sample sample;
  int hold_index = -1;  // judge rows inside a hold: 0..N
};

class RowSink {
 public:
  virtual ~RowSink() = default;
  virtual void row(const Row& r) = 0;
};

struct Command {
  bool control = false;  // run the depth controller this tick
  float target_bottom_m = 0;
};

class Sequencer {
 public:
  // Starts the mission clock at now_ms (the pre-descent packet's time = 0).
  void start(const Plan& plan, uint32_t now_ms);
  // One control tick; emits rows into `sink`.
  Command tick(uint32_t now_ms, const Sample& s, RowSink& sink);
  void abort(uint32_t now_ms, RowSink& sink, const char* reason);
  // Continues a mission after an ESPA reset: profile `profile`, in the leg of `phase` (a hold
  // restarts as its descent or ascent: the in-band timer did not survive the reset), with the
  // mission clock at `mission_time_s` (the last logged row). Earlier outcomes are unknown (pending).
  void resume(const Plan& plan, uint32_t now_ms, int profile, Phase phase, float mission_time_s);

  Phase phase() const { return phase_; }
  bool finished() const { return phase_ == Phase::Done || phase_ == Phase::Aborted; }
  int profile() const { return profile_; }
  HoldOutcome deepOutcome(int profile) const;
  HoldOutcome shallowOutcome(int profile) const;
  int judgeRows() const { return judge_rows_; }
  float missionTime(uint32_t now_ms) const { return static_cast<float>(now_ms - start_ms_) / 1000.0f; }
  int packetsPerHold() const;

  static constexpr int kMaxProfiles = 10;

 private:
  void enter(Phase p, uint32_t now_ms);
  void emit(RowSink& sink, RowKind kind, uint32_t now_ms, const char* phase, const Sample& s, int hold_index);
  void finishPhase(uint32_t now_ms, HoldOutcome o, const Sample& s, RowSink& sink);
  bool captured(const Sample& s) const;  // close enough to the target to start a hold
  bool inBand(const Sample& s) const;    // still inside tolerance - margin
  float target() const;
  bool deepPhase() const { return phase_ == Phase::Descent || phase_ == Phase::DeepHold; }

  Plan plan_;
  Phase phase_ = Phase::Idle;
  int profile_ = 0;
  uint32_t start_ms_ = 0;
  uint32_t phase_start_ms_ = 0;
  uint32_t hold_start_ms_ = 0;
  uint32_t next_judge_ms_ = 0;
  uint32_t next_sample_ms_ = 0;
  bool missed_slot_ = false;  // a hold packet fell due while the depth was invalid
  int hold_index_ = 0;
  float best_hold_s_ = 0;
  int judge_rows_ = 0;
  Sample last_;  // the latest valid sample (for event rows)
  char event_[48] = {};
  HoldOutcome deep_[kMaxProfiles] = {};
  HoldOutcome shallow_[kMaxProfiles] = {};
};

}  // namespace fs::mission
