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
  plan.float_length_m = ctx_.cascade.params().float_length_m;
  return plan;
}

void MissionJob::start(const CommandFrame&, uint32_t now_ms) {
  start_ms_ = now_ms;
  aborted_ = false;
  parked_ = false;
  settling_ = false;
  cp_profile_ = -1;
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
  saveCheckpoint();
}

void MissionJob::resume(const MissionCheckpoint& cp, uint32_t now_ms) {
  start_ms_ = now_ms;
  aborted_ = false;
  parked_ = false;
  cp_profile_ = -1;
  last_u_ = -1.0f;
  last_phase_ = mission::Phase::Idle;
  auto_ = cp.autonomous;
  settling_ = true;
  settle_target_set_ = false;
  settle_until_ms_ = now_ms + kResumeSettleMs;
  if (cp.neutral >= 0.0f && ctx_.usingCascade()) ctx_.cascade.seedNeutral(cp.neutral);
  ctx_.motion.useMissionSpeed();
  seq_.resume(plan(), now_ms, cp.profile, static_cast<mission::Phase>(cp.phase), ctx_.log.lastTimeS());
  next_control_ms_ = now_ms;
  char text[40];
  std::snprintf(text, sizeof text, "resumed_after_reset:%s", mission::phaseLabel(seq_.phase()));
  logEvent(now_ms, text);
  ctx_.event("mission %u resumed after an ESPA reset under water: profile %d, %s at t=%.1fs",
             static_cast<unsigned>(ctx_.log.mission()), seq_.profile(), mission::phaseLabel(seq_.phase()),
             static_cast<double>(seq_.missionTime(now_ms)));
  saveCheckpoint();
}

void MissionJob::saveCheckpoint() {
  cp_profile_ = seq_.profile();
  cp_phase_ = seq_.phase();
  MissionCheckpoint cp;
  cp.active = true;
  cp.mission = ctx_.log.mission();
  cp.profile = static_cast<uint8_t>(cp_profile_);
  cp.phase = static_cast<uint8_t>(cp_phase_);
  cp.autonomous = auto_;
  cp.zero_mbar = ctx_.depth.zeroMbar();
  const control::DepthEstimator& e = ctx_.cascade.estimator();
  if (ctx_.usingCascade() && e.initialised()) cp.neutral = e.neutral();
  ctx_.boot_state.saveCheckpoint(cp);
}

void MissionJob::logEvent(uint32_t now_ms, const char* text) {
  const DepthReading& d = ctx_.depth.latest();
  mission::Row r;
  r.kind = mission::RowKind::Event;
  r.profile = static_cast<uint16_t>(seq_.profile());
  r.time_s = seq_.missionTime(now_ms);
  r.phase = text;
  r.depth_m = d.top_m;
  r.sample.valid = d.valid;
  r.sample.pressure_kpa = d.pressure_kpa;
  r.sample.sensor_m = d.sensor_m;
  r.sample.top_m = d.top_m;
  r.sample.bottom_m = d.bottom_m;
  r.sample.syringe_u = ctx_.motion.uActual();
  row(r);
}

void MissionJob::park(uint32_t now_ms, const char* why) {
  char text[64];  // the log's phase field keeps the first 39 characters
  std::snprintf(text, sizeof text, "safe_park:%s", why);
  std::snprintf(park_cause_, sizeof park_cause_, "%s", why);
  logEvent(now_ms, text);
  seq_.abort(now_ms, *this, why);
  aborted_ = true;
  parked_ = true;
  finish(now_ms);
}

bool MissionJob::answerSensorFaults(uint32_t now_ms) {
  const SensorEvents& ev = ctx_.sensor_events;
  const SensorWatch& w = ctx_.sensors;
  char text[40];
  if (ev.depth_lost) {
    std::snprintf(text, sizeof text, "fault:%s:slow_sink", w.depthFault());
    logEvent(now_ms, text);
    // The control tick commands safeSinkU() from now on while the depth is not trusted.
    ctx_.signalSafeAction(protocol::SafeAction::SlowSink, w.depthFault(), ctx_.safeSinkU(), true);
  }
  if (ev.depth_back) logEvent(now_ms, "fault_cleared:bar02");
  if (ev.tof_lost) logEvent(now_ms, "fault:tof_lost:guard_blind");
  if (ev.tof_back) logEvent(now_ms, "fault_cleared:tof");
  if (w.batteryLow()) {
    std::snprintf(text, sizeof text, "low_battery_%umv", static_cast<unsigned>(w.batteryLowMv()));
    park(now_ms, text);
    return true;
  }
  if (!w.depthTrusted() && w.depthUntrustedMs(now_ms) >= kParkAfterMs) {
    park(now_ms, w.depthFault());
    return true;
  }
  return false;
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
  rec.current_ma = ctx_.battery_ma;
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
  if (answerSensorFaults(now_ms)) return true;

  if (static_cast<int32_t>(now_ms - next_control_ms_) < 0) return false;
  next_control_ms_ = now_ms + ctx_.pid.params().period_ms;

  const DepthReading& d = ctx_.depth.latest();
  const bool trusted = ctx_.sensors.depthTrusted();
  mission::Sample s;
  s.valid = d.valid && trusted;
  s.pressure_kpa = d.pressure_kpa;
  s.sensor_m = d.sensor_m;
  s.top_m = d.top_m;
  s.bottom_m = d.bottom_m;
  s.syringe_u = ctx_.motion.uActual();
  const mission::Command cmd = seq_.tick(now_ms, s, *this);
  if (seq_.profile() != cp_profile_ || seq_.phase() != cp_phase_) {
    if (!seq_.finished()) saveCheckpoint();
  }

  if (cmd.control) {
    control::ControlInput in{static_cast<float>(now_ms) / 1000.0f, d.bottom_m, s.valid, cmd.target_bottom_m,
                             ctx_.motion.uActual()};
    control::DepthController& controller = ctx_.controller();
    if (settling_) {
      if (static_cast<int32_t>(now_ms - settle_until_ms_) >= 0) {
        settling_ = false;
        last_phase_ = mission::Phase::Idle;  // the leg starts afresh, from rest
      } else {
        if (!settle_target_set_ && s.valid) {
          const mission::Plan p = plan();
          const float shallowest = p.shallow_top_m + p.float_length_m;
          settle_target_m_ = d.bottom_m < shallowest
                                 ? shallowest
                                 : (d.bottom_m > p.deep_bottom_m ? p.deep_bottom_m : d.bottom_m);
          settle_target_set_ = true;
        }
        if (settle_target_set_) in.target_bottom_m = settle_target_m_;
      }
    }
    if (seq_.phase() != last_phase_) {
      controller.reset(in);
      last_phase_ = seq_.phase();
      // The surface wait is a deliberate approach to the surface: the cascade's ice guard would sink us.
      if (last_phase_ == mission::Phase::SurfaceWait && ctx_.usingCascade())
        ctx_.cascade.supervisor().disarm();
    }
    float u = controller.update(in);
    if (!trusted) u = ctx_.safeSinkU();  // the seed PID would hold its last command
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
    // Surfacing is a controlled approach; without a trusted depth it would be blind.
    if (!aborted_ && !trusted) {
      park(now_ms, "surfacing_without_depth");
    } else {
      finish(now_ms);
    }
    return true;
  }
  return false;
}

void MissionJob::finish(uint32_t) {
  ctx_.boot_state.clearCheckpoint();
  ctx_.motion.stop();
  // A finished mission ends at the surface: empty the syringe so the float rises into radio range for
  // the download even when the surface wait ended short of it (held near neutral it would stay under).
  // An aborted one (STOP) leaves the motor stopped and latched; a parked one slightly heavy.
  if (parked_) {
    const float u = ctx_.safeSinkU();
    const bool moved = ctx_.motion.moveToU(u);
    ctx_.event(
        "safe park: syringe to u=%.2f%s, slightly heavy: the float sinks slowly to the bottom and stays; "
        "the mission's rows stay in the log for the download",
        static_cast<double>(u), moved ? "" : " refused (motion blocked): the syringe stays where it is");
    ctx_.signalSafeAction(protocol::SafeAction::Park, park_cause_, u, moved);
  } else if (!aborted_ && ctx_.motion.moveToU(0.0f)) {
    ctx_.event("recovery: syringe to u=0 so the float surfaces");
    ctx_.signalSafeAction(protocol::SafeAction::Surface, "mission_end", 0.0f, true);
  }
  char summary[160];
  int n = std::snprintf(summary, sizeof summary,
                        "mission %s:", parked_ ? "parked" : (aborted_ ? "aborted" : "complete"));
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
