#include "support/pool_plant.h"

#include "config.h"

namespace fs::test {

void PoolPlant::step(FloatRig& r) {
  if (!started) {
    started = true;
    last_ms = r.now;
  }
  const double dt = (r.now - last_ms) / 1000.0;
  last_ms = r.now;
  const double u = config::motorPosToU(physical_u ? static_cast<int32_t>(r.stepper.physical() - home_offset)
                                                  : r.stepper.pos);
  top_m += gain * (u - u_neutral) * dt;
  if (top_m < 0.0) top_m = 0.0;
  const double max_top = pool_depth_m - config::FLOAT_LENGTH_M;
  if (top_m > max_top) top_m = max_top;
  r.pressure.setTopDepth(top_m);
}

}  // namespace fs::test
