#include "power_test_job.h"

#include <cmath>

#include "config.h"

namespace fs::espa {

// ---- PowerTally ----

void PowerTally::reset(protocol::PowerMode mode, uint32_t now_ms) {
  *this = PowerTally{};
  mode_ = mode;
  start_ms_ = now_ms;
}

void PowerTally::add(float ma, uint16_t mv) {
  if (n_ == 0 || ma > peak_ma_) peak_ma_ = ma;
  if (n_ == 0 || mv < min_mv_) min_mv_ = mv;
  sum_ma_ += ma;
  sum_mv_ += mv;
  ++n_;
}

protocol::PowerFigures PowerTally::figures(uint32_t now_ms) const {
  protocol::PowerFigures f;
  f.mode = mode_;
  f.n = n_;
  f.dur_s = static_cast<float>(now_ms - start_ms_) / 1000.0f;
  if (n_ == 0) return f;
  f.mean_ma = static_cast<float>(sum_ma_ / n_);
  f.peak_ma = peak_ma_;
  f.mean_mv = static_cast<uint16_t>(std::lround(sum_mv_ / n_));
  f.min_mv = min_mv_;
  return f;
}

// ---- PowerTestJob ----

void PowerTestJob::start(const CommandFrame& cmd, uint32_t now_ms) {
  const args::PowerTest a = args::PowerTest::of(cmd);
  wait_ms_ = static_cast<uint32_t>(a.wait_s * 1000.0f);
  from_u_ = ctx_.motion.uActual();
  // Toward the side with more room, so the whole stroke fits: from u <= 0.5 the syringe fills first.
  const float stroke = a.stroke_u;
  far_u_ = from_u_ <= 0.5f ? std::fmin(1.0f, from_u_ + stroke) : std::fmax(0.0f, from_u_ - stroke);
  ctx_.motion.stop();  // waiting mode: outputs off, as between commands
  ctx_.motion.useMissionSpeed();
  phase_ = Phase::Waiting;
  phase_start_ms_ = now_ms;
  next_sample_ms_ = now_ms;
  tally_.reset(protocol::PowerMode::Waiting, now_ms);
  ctx_.event("POWER_TEST: waiting %.1f s, then u %.3f -> %.3f -> %.3f at %lu steps/s",
             static_cast<double>(a.wait_s), static_cast<double>(from_u_), static_cast<double>(far_u_),
             static_cast<double>(from_u_), static_cast<unsigned long>(ctx_.motion.missionSpeedHz()));
  char text[protocol::kSignalLen];
  protocol::formatPowerBegin(text, sizeof text, a.wait_s, std::fabs(far_u_ - from_u_),
                             ctx_.motion.missionSpeedHz(), from_u_);
  ctx_.signal(text);
}

protocol::PowerMode PowerTestJob::legMode(float to_u) const {
  return to_u > leg_from_u_ ? protocol::PowerMode::Filling : protocol::PowerMode::Emptying;
}

void PowerTestJob::sample(uint32_t now_ms) {
  if (static_cast<int32_t>(now_ms - next_sample_ms_) < 0) return;
  next_sample_ms_ += kSamplePeriodMs;
  if (static_cast<int32_t>(now_ms - next_sample_ms_) >= 0) next_sample_ms_ = now_ms + kSamplePeriodMs;
  float ma = 0.0f;
  uint16_t mv = 0;
  if (ctx_.hw.battery.readMilliamps(ma) && ctx_.hw.battery.readMillivolts(mv) && std::isfinite(ma))
    tally_.add(ma, mv);
}

bool PowerTestJob::reportPhase(uint32_t now_ms) {
  const protocol::PowerFigures f = tally_.figures(now_ms);
  if (tally_.empty()) return false;
  ctx_.event("POWER_TEST %s: mean %.1f mA, peak %.1f mA, battery %u mV (lowest %u mV), %lu samples in %.1f s",
             protocol::powerModeName(f.mode), static_cast<double>(f.mean_ma), static_cast<double>(f.peak_ma),
             static_cast<unsigned>(f.mean_mv), static_cast<unsigned>(f.min_mv),
             static_cast<unsigned long>(f.n), static_cast<double>(f.dur_s));
  char text[protocol::kSignalLen];
  protocol::formatPowerMode(text, sizeof text, f);
  ctx_.signal(text);
  return true;
}

bool PowerTestJob::startLeg(float to_u, uint32_t now_ms) {
  leg_from_u_ = ctx_.motion.uActual();
  tally_.reset(legMode(to_u), now_ms);
  phase_start_ms_ = now_ms;
  next_sample_ms_ = now_ms;
  const double steps = std::fabs(static_cast<double>(config::uToMotorPos(to_u) - ctx_.motion.position()));
  leg_timeout_ms_ = static_cast<uint32_t>(2000.0 * steps / ctx_.motion.missionSpeedHz()) + 2000;
  return ctx_.motion.moveToU(to_u);
}

bool PowerTestJob::end(protocol::PowerEnd how) {
  ctx_.motion.stop();
  if (how != protocol::PowerEnd::Done) {
    static constexpr const char* kWhy[] = {"", "STOP", "the TOF guard", "a leg overran its time",
                                           "no INA219 reading"};
    ctx_.event("POWER_TEST aborted: %s", kWhy[static_cast<int>(how)]);
  }
  char text[protocol::kSignalLen];
  protocol::formatPowerEnd(text, sizeof text, how);
  ctx_.signal(text);
  phase_ = Phase::Idle;
  return true;
}

bool PowerTestJob::tick(uint32_t now_ms) {
  if (phase_ == Phase::Idle) return true;
  if (ctx_.guard_event != GuardEvent::None) return end(protocol::PowerEnd::AbortedByTofGuard);
  if (phase_ == Phase::Waiting) {
    if (now_ms - phase_start_ms_ < wait_ms_) {
      sample(now_ms);
      return false;
    }
    if (!reportPhase(now_ms)) return end(protocol::PowerEnd::AbortedNoReading);
    phase_ = Phase::FirstLeg;
    if (!startLeg(far_u_, now_ms)) return end(protocol::PowerEnd::AbortedByTofGuard);
    return false;
  }
  // A leg: sample while the stepper runs (its ramps included: they are part of the move).
  if (ctx_.motion.moving()) {
    if (now_ms - phase_start_ms_ > leg_timeout_ms_) {
      ctx_.motion.emergencyStop("POWER_TEST leg timeout");
      return end(protocol::PowerEnd::AbortedByTimeout);
    }
    sample(now_ms);
    return false;
  }
  ctx_.motion.stop();
  if (!reportPhase(now_ms)) return end(protocol::PowerEnd::AbortedNoReading);
  if (phase_ == Phase::FirstLeg) {
    phase_ = Phase::SecondLeg;
    if (!startLeg(from_u_, now_ms)) return end(protocol::PowerEnd::AbortedByTofGuard);
    return false;
  }
  return end(protocol::PowerEnd::Done);
}

void PowerTestJob::abort(uint32_t) {
  if (phase_ != Phase::Idle) end(protocol::PowerEnd::AbortedByStop);
}

}  // namespace fs::espa
