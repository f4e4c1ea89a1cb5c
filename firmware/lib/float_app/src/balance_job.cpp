#include "balance_job.h"

namespace fs::espa {

void BalanceJob::begin(Stroke s, uint32_t now_ms) {
  stroke_ = s;
  stroke_start_ms_ = now_ms;
  if (s == Stroke::Extend) ctx_.motion.moveToU(1.0f);
  if (s == Stroke::Retract) ctx_.motion.moveToU(0.0f);
}

void BalanceJob::start(const CommandFrame&, uint32_t now_ms) {
  ctx_.motion.clearLatch();  // as in the seed: BALANCE (like HOME_MOTOR) re-arms motion
  ctx_.motion.useMissionSpeed();
  baseline_kpa_ = ctx_.depth.latest().pressure_kpa;
  above_ = 0;
  cycles_ = 0;
  next_sample_ms_ = now_ms;
  ctx_.event("BALANCE start: baseline %.2f kPa, stops at +%.1f kPa", static_cast<double>(baseline_kpa_),
             static_cast<double>(kStopDeltaKpa));
  begin(Stroke::Extend, now_ms);
}

bool BalanceJob::tick(uint32_t now_ms) {
  if (ctx_.guard_event == GuardEvent::TooFar) {
    ctx_.event("BALANCE aborted: TOF above safe range (emergency stop)");
    return true;
  }
  if (static_cast<int32_t>(now_ms - next_sample_ms_) >= 0) {
    next_sample_ms_ = now_ms + kSamplePeriodMs;
    const DepthReading& d = ctx_.depth.latest();
    if (d.valid) above_ = d.pressure_kpa > baseline_kpa_ + kStopDeltaKpa ? above_ + 1 : 0;
    if (above_ >= kConfirmSamples) {
      ctx_.motion.stop();
      ctx_.event("BALANCE complete: pressure %.2f kPa (+%.2f) after %d cycle(s); syringe left at u=%.3f",
                 static_cast<double>(d.pressure_kpa), static_cast<double>(d.pressure_kpa - baseline_kpa_),
                 cycles_, static_cast<double>(ctx_.motion.uActual()));
      return true;
    }
  }
  const uint32_t elapsed = now_ms - stroke_start_ms_;
  switch (stroke_) {
    case Stroke::Extend:
    case Stroke::Retract:
      if (!ctx_.motion.moving()) {
        begin(stroke_ == Stroke::Extend ? Stroke::HoldFull : Stroke::HoldEmpty, now_ms);
      } else if (elapsed > kStrokeTimeoutMs) {
        ctx_.motion.emergencyStop("balance stroke timeout");
        ctx_.event("BALANCE aborted: stroke timeout after %lu ms (emergency stop)",
                   static_cast<unsigned long>(kStrokeTimeoutMs));
        return true;
      }
      return false;
    case Stroke::HoldFull:
      if (elapsed >= kHoldMs) begin(Stroke::Retract, now_ms);
      return false;
    case Stroke::HoldEmpty:
      if (elapsed < kHoldMs) return false;
      if (++cycles_ >= kMaxCycles) {
        ctx_.motion.stop();
        ctx_.event("BALANCE gave up after %d cycles: pressure never rose %.1f kPa above the baseline",
                   cycles_, static_cast<double>(kStopDeltaKpa));
        return true;
      }
      begin(Stroke::Extend, now_ms);
      return false;
  }
  return false;
}

void BalanceJob::abort(uint32_t) {
  ctx_.event("BALANCE aborted by STOP");
}

}  // namespace fs::espa
