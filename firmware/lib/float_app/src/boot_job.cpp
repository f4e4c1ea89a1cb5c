#include "boot_job.h"

#include "config.h"

namespace fs::espa {

// The whole boot (zeroing, then homing or the under-water fix) is the float's own job: announced
// as the boot homing so the station shows it as such, never as a command it did not send.
void BootJob::start(const CommandFrame& cmd, uint32_t now_ms) {
  cmd_ = cmd;
  zeroing_ = true;
  underwater_ = false;
  resume_mission_ = false;
  announce_.begin(protocol::JobCause::Boot, DepthSensor::kZeroingMs / 1000.0f + HomingJob::expectedSeconds(),
                  now_ms);
}

bool BootJob::tick(uint32_t now_ms) {
  announce_.tick(now_ms);
  if (zeroing_) {
    if (!ctx_.depth.zeroing()) {
      zeroing_ = false;
      decide(now_ms);
    }
    return false;
  }
  if (!homing_.finished()) return false;
  if (underwater_) afterUnderwaterFix();
  announce_.end(ctx_.motion.homed() ? protocol::JobResult::Done : protocol::JobResult::Failed);
  return true;
}

// After the zeroing second: at the surface (home as usual) or under water (no homing stroke).
void BootJob::decide(uint32_t now_ms) {
  const bool in_mission = ctx_.boot_state.checkpoint(checkpoint_);
  const float stored = in_mission ? checkpoint_.zero_mbar : ctx_.boot_state.surfaceZeroMbar();
  const float measured = ctx_.depth.zeroMbar();
  const bool have_pressure = !ctx_.depth.zeroFromDefault();
  const float excess = measured - stored;
  underwater_ =
      have_pressure && stored > 0 && excess > (in_mission ? kSubmergedInMissionMbar : kSubmergedMbar);
  if (underwater_) {
    ctx_.depth.useZero(stored);
    resume_mission_ = in_mission;
    ctx_.event(
        "boot under water: %.1f mbar is %.0f mbar above the surface zero %.1f (top ~%.2f m)%s: no "
        "homing stroke (it ends at u=0, a blind rise); syringe position from the TOF",
        static_cast<double>(measured), static_cast<double>(excess), static_cast<double>(stored),
        static_cast<double>(excess * 100.0 / (config::WATER_DENSITY_FRESH * config::GRAVITY) -
                            config::FLOAT_TOP_TO_SENSOR_M),
        in_mission ? ", mission in flight" : "");
    ctx_.motion.startTofFix(now_ms);
    return;
  }
  if (in_mission) {
    ctx_.event(
        "mission %u was interrupted by a reset at the surface: not resumed (its rows stay in the log; "
        "GO starts the next one)",
        static_cast<unsigned>(checkpoint_.mission));
    ctx_.boot_state.clearCheckpoint();
  }
  if (have_pressure) ctx_.boot_state.saveSurfaceZero(measured);
  ctx_.event("boot: surface zero %.1f mbar%s", static_cast<double>(measured),
             have_pressure ? "" : " (no valid pressure: default)");
  homing_.startForBoot(cmd_, now_ms);
}

void BootJob::afterUnderwaterFix() {
  if (!ctx_.motion.homed()) {
    ctx_.event(
        "boot under water: no TOF reading, syringe position unknown: motion blocked, the syringe "
        "stays where it is (HOME_MOTOR once on deck)");
    ctx_.signalSafeAction(protocol::SafeAction::MotionBlocked, "boot_under_water", -1.0f, false);
    ctx_.boot_state.clearCheckpoint();
    resume_mission_ = false;
    return;
  }
  if (resume_mission_) return;
  const float u = ctx_.safeSinkU();
  const bool moved = ctx_.motion.moveToU(u);
  ctx_.event(
      "boot under water with no mission in flight: safe park, syringe to u=%.2f (slightly heavy): "
      "the float settles on the bottom",
      static_cast<double>(u));
  ctx_.signalSafeAction(protocol::SafeAction::Park, "boot_under_water", u, moved);
}

}  // namespace fs::espa
