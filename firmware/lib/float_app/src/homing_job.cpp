#include "homing_job.h"

namespace fs::espa {

void HomingJob::start(const CommandFrame&, uint32_t now_ms) {
  ctx_.event("homing:start tof=%dmm", ctx_.motion.lastTofMm());
  ctx_.motion.startHoming(now_ms);
}

bool HomingJob::tick(uint32_t) {
  switch (ctx_.motion.homingStatus()) {
    case HomingStatus::Done:
      ctx_.event("homing:%s", ctx_.motion.homingDetail());
      return true;
    case HomingStatus::Failed:
      ctx_.event("homing:failed %s tof=%dmm; motion blocked until HOME_MOTOR succeeds",
                 ctx_.motion.homingDetail(), ctx_.motion.lastTofMm());
      return true;
    default:
      return false;
  }
}

void HomingJob::abort(uint32_t) {
  ctx_.event("homing:aborted by STOP");
}

}  // namespace fs::espa
