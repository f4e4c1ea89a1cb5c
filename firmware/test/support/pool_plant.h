// A deliberately simple pool for FloatApp tests (the physics lives in firmware/sim): the float
// moves at v = gain * (u - u_neutral) m/s with u the syringe's believed fraction, floats with its
// top at the surface at most, and the rig's pressure sensor follows its depth.
#pragma once

#include "support/float_rig.h"

namespace fs::test {

struct PoolPlant {
  double top_m = 0.0;
  double gain = 0.3;       // m/s per unit of u
  double u_neutral = 0.3;  // the seed's PD alone leaves an offset here: the tests tune PARAMS
  double pool_depth_m = 4.0;
  // u from the piston (the stepper's physical position, zeroed where homing puts 0) instead of the
  // believed count: for tests where the count is lost (a reset).
  bool physical_u = false;
  int64_t home_offset = 0;  // the stepper's offset right after the first homing
  uint32_t last_ms = 0;
  bool started = false;

  void attach(FloatRig& rig) {
    rig.before_tick = [this](FloatRig& r) { step(r); };
  }
  void step(FloatRig& r);
};

}  // namespace fs::test
