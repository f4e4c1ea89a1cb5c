#include "mission_job.h"

#include <cmath>
#include <cstdio>

#include "config.h"
#include "mission_log/record.h"
#include "packets.h"

namespace fs::espa {

mission::Plan MissionJob::plan() const {
  const MissionProfile& p = ctx_.settings.profile;
  mission::Plan plan;
  plan.count = auto_ && p.count > kAutoMaxProfiles ? kAutoMaxProfiles : p.count;
  plan.deep_bottom_m = p.deep_bottom_m;
  plan.shallow_top_m = p.shallow_top_m;
  plan.tolerance_m = p.tolerance_m;
  plan.hold_s = p.hold_s;
  plan.descent_timeout_s = p.descent_timeout_s;
  plan.ascent_timeout_s = p.ascent_timeout_s;
  plan.surface_offset_m = ctx_.settings.surface_offset_m;
  plan.surface_wait_s = kSurfaceWaitS;
  plan.judge_period_ms = config::JUDGE_PACKET_PERIOD_MS;
  plan.sample_period_ms = config::JUDGE_PACKET_PERIOD_MS < 5000 ? 500 : 1000;
  plan.float_length_m = static_cast<float>(config::FLOAT_LENGTH_M);
  return plan;
}

void MissionJob::start(const CommandFrame&, uint32_t now_ms) {
  start_ms_ = now_ms;
  aborted_ = false;
  last_u_ = -1.0f;
  last_phase_ = mission::Phase::Idle;
  const uint16_t mission = ctx_.log.startMission();
  sendPreDescent(ctx_, now_ms);
  const mission::Plan p = plan();
  ctx_.event("mission %u%s: %d profile(s), deep %.2f m bottom, shallow %.2f m top, +/-%.2f m, hold %.0f s",
             static_cast<unsigned>(mission), auto_ ? " (auto)" : "", p.count,
             static_cast<double>(p.deep_bottom_m), static_cast<double>(p.shallow_top_m),
             static_cast<double>(p.tolerance_m), static_cast<double>(p.hold_s));
  ctx_.motion.useMissionSpeed();
  seq_.start(p, now_ms);
  next_control_ms_ = now_ms;
}

void MissionJob::row(const mission::Row& r) {
  mission_log::Record rec;
  mission_log::setCompany(rec, ctx_.settings.company);
  rec.profile_id = r.profile;
  rec.time_s = r.time_s;
  rec.pressure_kpa = r.sample.pressure_kpa;
  rec.depth_m = r.depth_m;
  mission_log::setPhase(rec, r.phase);
  rec.sensor_depth_m = r.sample.sensor_m;
  rec.syringe_u = r.sample.syringe_u;
  rec.kind = r.kind == mission::RowKind::Judge
                 ? mission_log::RecordKind::Judge
                 : (r.kind == mission::RowKind::Event ? mission_log::RecordKind::Event
                                                      : mission_log::RecordKind::Sample);
  rec.depth_top_m = r.sample.top_m;
  rec.depth_bottom_m = r.sample.bottom_m;
  rec.utc_ms = ctx_.settings.utcMs(ctx_.now_ms);
  if (!ctx_.log.append(rec) && r.kind != mission::RowKind::Sample) {
    ctx_.event("flash write failed (mission continues): %s", r.phase);
  }
  if (r.kind == mission::RowKind::Event) {
    ctx_.event("profile %u t=%.1fs %s top=%.2f bottom=%.2f", static_cast<unsigned>(r.profile),
               static_cast<double>(r.time_s), r.phase, static_cast<double>(r.sample.top_m),
               static_cast<double>(r.sample.bottom_m));
  }
}

bool MissionJob::tick(uint32_t now_ms) {
  if (aborted_) return true;
  const GuardEvent guard = ctx_.guard_event;
  if (guard == GuardEvent::TooFar) {
    seq_.abort(now_ms, *this, "tof_above_safe_range");
    aborted_ = true;
    finish(now_ms);
    return true;
  }
  if (guard == GuardEvent::TooClose)
    ctx_.event("syringe at its extension limit (TOF): deeper targets refused");

  if (static_cast<int32_t>(now_ms - next_control_ms_) < 0) return false;
  next_control_ms_ = now_ms + ctx_.pid.params().period_ms;

  const DepthReading& d = ctx_.depth.latest();
  mission::Sample s;
  s.valid = d.valid;
  s.pressure_kpa = d.pressure_kpa;
  s.sensor_m = d.sensor_m;
  s.top_m = d.top_m;
  s.bottom_m = d.bottom_m;
  s.syringe_u = ctx_.motion.uActual();
  const mission::Command cmd = seq_.tick(now_ms, s, *this);

  if (cmd.control) {
    control::ControlInput in{static_cast<float>(now_ms) / 1000.0f, d.bottom_m, d.valid, cmd.target_bottom_m,
                             ctx_.motion.uActual()};
    control::DepthController& controller = ctx_.controller();
    if (seq_.phase() != last_phase_) {
      controller.reset(in);
      last_phase_ = seq_.phase();
      // The surface wait is a deliberate approach to the surface: the cascade's ice guard would sink us.
      if (last_phase_ == mission::Phase::SurfaceWait && ctx_.usingCascade())
        ctx_.cascade.supervisor().disarm();
    }
    const float u = controller.update(in);
    if (last_u_ < 0.0f || std::fabs(u - last_u_) >= kMinRetargetU) {
      if (ctx_.motion.moveToU(u)) last_u_ = u;
    }
    if (ctx_.settings.debug && static_cast<int32_t>(now_ms - next_debug_ms_) >= 0) {
      next_debug_ms_ = now_ms + 1000;  // DEBUG: one control line per second, not per tick (the seed flooded)
      ctx_.bench(false, "ctl t=%.1f %s bottom=%.3f target=%.3f u=%.4f u_act=%.4f %s",
                 static_cast<double>(seq_.missionTime(now_ms)), mission::phaseLabel(seq_.phase()),
                 static_cast<double>(d.bottom_m), static_cast<double>(cmd.target_bottom_m),
                 static_cast<double>(u), static_cast<double>(ctx_.motion.uActual()), controller.name());
    }
  }
  if (seq_.finished()) {
    finish(now_ms);
    return true;
  }
  return false;
}

void MissionJob::finish(uint32_t) {
  ctx_.motion.stop();
  // A finished mission ends at the surface: empty the syringe so the float rises into radio range for
  // the download even when the surface wait ended short of it (held near neutral it would stay under).
  // An aborted one (STOP) leaves the motor stopped and latched.
  if (!aborted_ && ctx_.motion.moveToU(0.0f)) ctx_.event("recovery: syringe to u=0 so the float surfaces");
  char summary[160];
  int n = std::snprintf(summary, sizeof summary, "mission %s:", aborted_ ? "aborted" : "complete");
  for (int k = 1; k <= plan().count && n > 0 && static_cast<size_t>(n) < sizeof summary; ++k) {
    n += std::snprintf(summary + n, sizeof summary - static_cast<size_t>(n), " P%d deep=%s shallow=%s", k,
                       mission::outcomeName(seq_.deepOutcome(k)),
                       mission::outcomeName(seq_.shallowOutcome(k)));
  }
  ctx_.event("%s; %d judge packets", summary, seq_.judgeRows());
}

void MissionJob::abort(uint32_t now_ms) {
  seq_.abort(now_ms, *this, "stop");
  aborted_ = true;
  finish(now_ms);
}

}  // namespace fs::espa
