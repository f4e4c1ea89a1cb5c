#include "bench_jobs.h"

#include <cmath>
#include <cstdlib>

#include "config.h"

namespace fs::espa {

namespace {

// How a timed bench job (SYRINGE_SET, PID_HOLD, PID_STEP) ends, said the same way by each: a console
// line and the `SIG bench end` with its result.
bool endedByTofGuard(Context& ctx, const char* test) {
  if (ctx.guard_event != GuardEvent::TooFar) return false;
  ctx.bench(true, "aborted: TOF above safe range (emergency stop)");
  ctx.signalBenchEnd(test, protocol::BenchResult::AbortedByTofGuard);
  return true;
}

bool endedOnTime(Context& ctx, const char* test, uint32_t elapsed_ms, uint32_t dur_ms) {
  if (elapsed_ms < dur_ms) return false;
  ctx.motion.stop();
  ctx.bench(true, "done");
  ctx.signalBenchEnd(test, protocol::BenchResult::Done);
  return true;
}

void endedByStop(Context& ctx, const char* test) {
  ctx.bench(true, "aborted by STOP");
  ctx.signalBenchEnd(test, protocol::BenchResult::AbortedByStop);
}

}  // namespace

// ---- TEST_STEPS ----

void TestStepsJob::start(const CommandFrame& cmd, uint32_t now_ms) {
  const int32_t n = args::TestSteps::of(cmd).n;
  start_ms_ = now_ms;
  from_ = ctx_.motion.position();
  const uint32_t speed = ctx_.settings.test_freq_hz;
  // Any i32 is accepted; the move stops at the end of the travel instead of running into a stop.
  const int32_t target = ctx_.motion.relativeTarget(n);
  const int64_t steps = static_cast<int64_t>(target) - from_;
  const double nominal_ms = std::fabs(static_cast<double>(steps)) * 1000.0 / speed;
  timeout_ms_ = static_cast<uint32_t>(2.0 * nominal_ms) + 2000;
  refused_ = !ctx_.motion.moveRelative(n, speed);
  if (refused_) {
    ctx_.event("TEST_STEPS %ld refused: beyond the syringe's extension limit", static_cast<long>(n));
    return;
  }
  if (steps != n) {
    ctx_.event("TEST_STEPS %ld clamped to %lld steps: target pos %ld (travel %ld..%ld)", static_cast<long>(n),
               static_cast<long long>(steps), static_cast<long>(target),
               static_cast<long>(config::MOTOR_INVERT_LOGICAL ? -config::MOTOR_MAX_STEPS : 0),
               static_cast<long>(config::MOTOR_INVERT_LOGICAL ? 0 : config::MOTOR_MAX_STEPS));
  }
  ctx_.event("TEST_STEPS %ld at %u steps/s from pos %ld", static_cast<long>(n), static_cast<unsigned>(speed),
             static_cast<long>(from_));
}

bool TestStepsJob::tick(uint32_t now_ms) {
  if (refused_) return true;
  if (ctx_.guard_event != GuardEvent::None) {
    ctx_.event("TEST_STEPS stopped by the TOF guard (%s) at pos %ld tof=%dmm",
               ctx_.guard_event == GuardEvent::TooFar ? "above safe range: emergency" : "extension limit",
               static_cast<long>(ctx_.motion.position()), ctx_.motion.lastTofMm());
    ctx_.motion.stop();
    return true;
  }
  if (!ctx_.motion.moving()) {
    ctx_.motion.stop();
    ctx_.event("TEST_STEPS done: pos %ld (moved %ld) tof=%dmm", static_cast<long>(ctx_.motion.position()),
               static_cast<long>(ctx_.motion.position() - from_), ctx_.motion.lastTofMm());
    return true;
  }
  if (now_ms - start_ms_ > timeout_ms_) {
    ctx_.motion.emergencyStop("movement timeout");
    ctx_.event("TEST_STEPS timeout after %lu ms at pos %ld: emergency stop",
               static_cast<unsigned long>(timeout_ms_), static_cast<long>(ctx_.motion.position()));
    return true;
  }
  return false;
}

void TestStepsJob::abort(uint32_t) {}

// ---- SYRINGE_SET ----

void SyringeSetJob::start(const CommandFrame& cmd, uint32_t now_ms) {
  const args::SyringeSet a = args::SyringeSet::of(cmd);
  const float u = a.u;
  const float dur = a.dur_s;
  start_ms_ = now_ms;
  dur_ms_ = static_cast<uint32_t>(dur * 1000.0f);
  next_log_ms_ = now_ms;
  ctx_.motion.useMissionSpeed();
  ctx_.motion.moveToU(u);
  ctx_.bench(true, "SYRINGE_SET u=%.4f target_steps=%ld dur=%.1fs", static_cast<double>(u),
             static_cast<long>(config::uToMotorPos(u)), static_cast<double>(dur));
  protocol::BenchBegin b;
  b.test = "SYRINGE_SET";
  b.dur_s = dur;
  b.u = u;
  ctx_.signalBenchBegin(b);
}

bool SyringeSetJob::tick(uint32_t now_ms) {
  if (endedByTofGuard(ctx_, name())) return true;
  if (static_cast<int32_t>(now_ms - next_log_ms_) >= 0) {
    next_log_ms_ += kLogPeriodMs;
    const DepthReading& d = ctx_.depth.latest();
    protocol::BenchSample s;
    s.t_ms = now_ms - start_ms_;
    s.depth_m = d.bottom_m;
    s.motor_pos = ctx_.motion.position();
    ctx_.signalBenchSample(s);
  }
  return endedOnTime(ctx_, name(), now_ms - start_ms_, dur_ms_);
}

void SyringeSetJob::abort(uint32_t) {
  endedByStop(ctx_, name());
}

// ---- PID_HOLD / PID_STEP ----

void PidBenchJob::start(const CommandFrame& cmd, uint32_t now_ms) {
  if (step_) {
    target_ = args::PidStep::of(cmd).depth_m;
    dur_ms_ = kStepDurationMs;
  } else {
    const args::PidHold a = args::PidHold::of(cmd);
    target_ = a.depth_m;
    dur_ms_ = static_cast<uint32_t>(a.dur_s * 1000.0f);
  }
  log_period_ms_ = step_ ? 100 : 200;
  start_ms_ = now_ms;
  next_log_ms_ = now_ms;
  next_control_ms_ = now_ms;
  last_u_ = -1.0f;
  ctx_.motion.useMissionSpeed();
  const DepthReading& d = ctx_.depth.latest();
  ctx_.controller().reset(control::ControlInput{static_cast<float>(now_ms) / 1000.0f, d.bottom_m, d.valid,
                                                target_, ctx_.motion.uActual()});
  const control::PidParams& p = ctx_.pid.params();
  ctx_.bench(
      true, "%s depth=%.3f m (bottom) dur=%.1fs controller=%s kp=%.4f ki=%.4f kd=%.4f period=%u alpha_d=%.3f",
      name(), static_cast<double>(target_), static_cast<double>(dur_ms_) / 1000.0, ctx_.controller().name(),
      static_cast<double>(p.kp), static_cast<double>(p.ki), static_cast<double>(p.kd),
      static_cast<unsigned>(p.period_ms), static_cast<double>(p.alpha_d));
  protocol::BenchBegin b;
  b.test = name();
  b.dur_s = static_cast<float>(dur_ms_) / 1000.0f;
  b.target_m = target_;
  b.controller = ctx_.controller().name();
  ctx_.signalBenchBegin(b);
}

bool PidBenchJob::tick(uint32_t now_ms) {
  if (endedByTofGuard(ctx_, name())) return true;
  const DepthReading& d = ctx_.depth.latest();
  if (static_cast<int32_t>(now_ms - next_control_ms_) >= 0) {
    next_control_ms_ = now_ms + ctx_.pid.params().period_ms;
    const float u = ctx_.controller().update(control::ControlInput{
        static_cast<float>(now_ms) / 1000.0f, d.bottom_m, d.valid, target_, ctx_.motion.uActual()});
    if (last_u_ < 0.0f || std::fabs(u - last_u_) >= 0.001f) {
      if (ctx_.motion.moveToU(u)) last_u_ = u;
    }
  }
  if (static_cast<int32_t>(now_ms - next_log_ms_) >= 0) {
    next_log_ms_ += log_period_ms_;
    protocol::BenchSample s;
    s.t_ms = now_ms - start_ms_;
    s.depth_m = d.bottom_m;
    s.u = last_u_ < 0 ? 0 : last_u_;
    s.motor_pos = ctx_.motion.position();
    ctx_.signalBenchSample(s);
  }
  return endedOnTime(ctx_, name(), now_ms - start_ms_, dur_ms_);
}

void PidBenchJob::abort(uint32_t) {
  endedByStop(ctx_, name());
}

}  // namespace fs::espa
