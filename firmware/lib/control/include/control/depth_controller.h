// The depth-control interface shared by the seed PID and stronger controllers, so the mission and
// the bench commands can switch between them at runtime. Depths are of the float's BOTTOM, metres,
// positive down (the deep hold is bottom-referenced; callers convert top-referenced targets with
// config::FLOAT_LENGTH_M). u is the syringe fraction: 0 = empty (floats), 1 = full (sinks).
#pragma once

namespace fs::control {

struct ControlInput {
  float now_s;           // monotonic time
  float depth_bottom_m;  // measured depth of the bottom of the float
  bool depth_valid;      // false: sensor missing or implausible this tick
  float target_bottom_m;
  float u_actual;  // believed piston position as a fraction of travel
};

class DepthController {
 public:
  virtual ~DepthController() = default;
  virtual const char* name() const = 0;
  // Called when a controlled phase starts (new target or controller switch).
  virtual void reset(const ControlInput& in) = 0;
  // Returns the syringe command u in [0, 1]. Fixed memory: no allocation after construction.
  virtual float update(const ControlInput& in) = 0;
};

}  // namespace fs::control
