// A kinematic stand-in, not a heave model: the float moves at v = gain * (u - u_neutral) m/s with
// u the syringe's fraction, floats with its top at the surface at most, and the rig's pressure
// sensor follows its depth. Its users (float_mission, float_safety and link_end_to_end tests) check
// FloatApp's command cycle, sequencing, logging, replay and fault handling on the fakes of
// support/fakes.h; they need a depth that answers the syringe, nothing about how a float moves.
// Nothing here is judged as physics: depth control, the supervisor and the mission on a real float
// are tested on float-sim's model (fs::sim::Plant through support/control_plant.h, the corner and
// estimator tests, firmware/sim/test and bench/control). Physics is fixed there, in one place.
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
