#include "homing_job.h"

#include "config.h"

namespace fs::espa {

float HomingJob::expectedSeconds() {
  const double mm = config::TRAVEL_MM + (config::TOF_HOMING_THRESHOLD - config::TOF_HOMING_APPROACH_MM);
  return static_cast<float>(mm * config::STEPS_PER_MM / config::MOTOR_HOMING_SPEED_HZ);
}

void HomingJob::start(const CommandFrame& cmd, uint32_t now_ms) {
  startForBoot(cmd, now_ms);
  announce_.begin(protocol::JobCause::Command, expectedSeconds(), now_ms);
}

void HomingJob::startForBoot(const CommandFrame&, uint32_t now_ms) {
  ctx_.event("homing:start tof=%dmm", ctx_.motion.lastTofMm());
  ctx_.motion.startHoming(now_ms);
}

bool HomingJob::tick(uint32_t now_ms) {
  announce_.tick(now_ms);
  return finished();
}

bool HomingJob::finished() {
  switch (ctx_.motion.homingStatus()) {
    case HomingStatus::Done:
      ctx_.event("homing:%s", ctx_.motion.homingDetail());
      announce_.end(protocol::JobResult::Done);
      return true;
    case HomingStatus::Failed:
      ctx_.event("homing:failed %s tof=%dmm; motion blocked until HOME_MOTOR succeeds",
                 ctx_.motion.homingDetail(), ctx_.motion.lastTofMm());
      announce_.end(protocol::JobResult::Failed);
      return true;
    default:
      return false;
  }
}

void HomingJob::abort(uint32_t) {
  ctx_.event("homing:aborted by STOP");
  announce_.end(protocol::JobResult::Aborted);
}

}  // namespace fs::espa
