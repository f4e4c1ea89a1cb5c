// The cascade depth controller (docs/physics.md §5): an EKF on [depth, velocity, neutral point, drag
// factor], a saturated velocity guidance v_ref = v_max tanh(e / delta) that starts braking about delta
// before the target (steeper within near_band_m of it), a model-inverting inner loop slew-limited to
// the stepper's stroke rate and kept out of the ice guard's trip envelope (governor), an independent
// ice-ceiling supervisor, and a slow-sink fail-safe when the depth goes invalid. Fixed memory: all
// state lives in the object, nothing is allocated after construction.
#pragma once

#include <cstddef>
#include <cstdint>

#include "control/cascade_params.h"
#include "control/depth_controller.h"
#include "control/estimator.h"
#include "control/supervisor.h"

namespace fs::control {

class CascadeController : public DepthController {
 public:
  explicit CascadeController(const CascadeParams& params = CascadeParams{});

  const char* name() const override { return "cascade"; }
  void reset(const ControlInput& in) override;
  float update(const ControlInput& in) override;

  // Replaces the whole parameter set if valid (true); otherwise keeps the old one, returns false and
  // `err` says why.
  bool setParams(const CascadeParams& params, char* err, std::size_t cap);
  // Sets one parameter by name (CASCADE_SET), the same way.
  bool setParam(const char* name, float value, char* err, std::size_t cap);
  const CascadeParams& params() const { return params_; }

  const DepthEstimator& estimator() const { return estimator_; }
  // After an ESPA reset mid-mission: start from the neutral point learned before it (a cold
  // estimator, unsure of b and of the speed the float still has, overshoots its first legs).
  void seedNeutral(float b) {
    estimator_.seedNeutral(b, kSeededNeutralSigma);
    supervisor_.seedNeutral(b, kSeededNeutralSigma);
  }
  static constexpr float kSeededNeutralSigma = 0.03f;
  const IceCeilingSupervisor& supervisor() const { return supervisor_; }
  IceCeilingSupervisor& supervisor() { return supervisor_; }
  bool failsafe() const { return failsafe_; }
  uint32_t failsafeEntries() const { return failsafe_entries_; }
  float velocityReference() const { return v_ref_; }
  // Guidance and velocity-loop scale for this float's authority and stroke (cascade_params.h).
  float jerkScale() const;

 private:
  void applyParams();
  float dtSince(float now_s);
  // u_cmd, or the lightest heavier position (at most u_fastest_heavy) the ice guard is content with.
  float governed(float u_cmd, float u_fastest_heavy) const;

  CascadeParams params_;
  DepthEstimator estimator_;
  IceCeilingSupervisor supervisor_;
  float last_now_s_ = 0.0f;
  bool has_time_ = false;
  float last_u_actual_ = 0.0f;
  float last_cmd_ = 0.0f;
  float last_valid_s_ = 0.0f;
  float v_ref_ = 0.0f;
  bool failsafe_ = false;
  uint32_t failsafe_entries_ = 0;
};

}  // namespace fs::control
