// Ice-ceiling supervisor (runtime assurance, docs/physics.md §5.4). Independent of whichever controller it
// guards: it keeps its own depth estimator, predicts the shallowest point the top of the float would
// reach if full sink were commanded now (from the current syringe position and velocity, with
// worst-case authority, drag and stroke rate), and overrides the command with full sink while that
// point lies within the margin below the ice. Every intervention is counted.
#pragma once

#include <cstdint>

#include "control/depth_controller.h"
#include "control/estimator.h"

namespace fs::control {

struct SupervisorParams {
  EstimatorParams estimator;
  bool enabled = true;
  float ice_top_m = 0.0f;  // top depth of the ice underside
  float margin_m = 0.15f;  // keep the predicted closest approach this far below the ice
  float release_hysteresis_m = 0.05f;
  float arm_top_m = 0.25f;  // armed once the top has been this deep (the float starts in the hole)
  // Worst-case fractions of the modelled kb: weaker when braking (u above neutral), stronger while
  // the syringe is still below neutral and the float keeps accelerating toward the ice.
  float authority_factor = 0.8f;
  float rise_authority_factor = 1.2f;
  float drag_factor = 0.5f;       // worst-case fraction of the modelled drag (drag helps braking)
  float neutral_margin = 0.02f;   // worst-case error of the learned neutral point (stroke)
  float stroke_s = 15.7f * 1.1f;  // worst-case full-stroke time
  float reaction_s = 0.10f;       // tick plus stepper start before the syringe moves
};

class IceCeilingSupervisor {
 public:
  explicit IceCeilingSupervisor(const SupervisorParams& params = SupervisorParams{});

  void setParams(const SupervisorParams& params);
  const SupervisorParams& params() const { return params_; }

  // Filters a command: returns u_cmd, or 1 (full sink) while intervening.
  // Carries the neutral point learned before an ESPA reset into the supervisor's own estimator.
  void seedNeutral(float b, float sigma) { estimator_.seedNeutral(b, sigma); }
  float update(const ControlInput& in, float u_cmd);
  // The float is brought to the surface on purpose (recovery): stay quiet until the next dive.
  void disarm() {
    armed_ = false;
    active_ = false;
  }

  bool armed() const { return armed_; }
  bool active() const { return active_; }
  uint32_t interventions() const { return interventions_; }
  float lastPredictedTopM() const { return predicted_top_; }

  // Shallowest top depth reached when full sink is commanded now from (top, velocity, u) with the
  // worst-case model around the neutral point b. Bounded forward simulation, no allocation.
  float predictClosestTop(float top_m, float velocity_mps, float u, float neutral) const;

  // How far the closest approach would stay below the trip level if the syringe were at u now (from
  // the guard's own estimate of the float; negative: it would trip). A controller asks before it
  // lightens the float so that it never needs the guard's full-sink answer.
  float headroomM(float u) const;

  const DepthEstimator& estimator() const { return estimator_; }

 private:
  SupervisorParams params_;
  DepthEstimator estimator_;
  float last_now_s_ = 0.0f;
  float last_u_ = 0.0f;
  bool has_time_ = false;
  bool armed_ = false;
  bool active_ = false;
  uint32_t interventions_ = 0;
  float predicted_top_ = 0.0f;
};

// Any depth controller (the PID fallback, say) with the ice guard in front of its output.
class SupervisedController : public DepthController {
 public:
  SupervisedController(DepthController& inner, const SupervisorParams& params = SupervisorParams{})
      : inner_(inner), supervisor_(params) {}
  const char* name() const override { return inner_.name(); }
  void reset(const ControlInput& in) override { inner_.reset(in); }
  float update(const ControlInput& in) override { return supervisor_.update(in, inner_.update(in)); }
  IceCeilingSupervisor& supervisor() { return supervisor_; }
  const IceCeilingSupervisor& supervisor() const { return supervisor_; }

 private:
  DepthController& inner_;
  IceCeilingSupervisor supervisor_;
};

}  // namespace fs::control
