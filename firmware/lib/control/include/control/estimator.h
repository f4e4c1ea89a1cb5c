// Extended Kalman filter on x = [depth, vertical velocity, neutral point, drag factor] of the float,
// fed with the measured bottom depth and the believed syringe position. The neutral point b is the
// syringe fraction at which the float neither rises nor sinks; learning it online is what lets one
// controller fly floats of different trim, air content and temperature (docs/physics.md §5.1). The drag
// factor chi scales the configured drag: a team's C_d guess and the linear drag it cannot know are
// off by up to 2x, and without chi that error at cruise speed is learned as a wrong neutral point
// that the float then overshoots the hold with. Fixed memory, float math.
#pragma once

namespace fs::control {

struct EstimatorParams {
  float kb_mps2 = 0.070f;        // acceleration per full stroke away from neutral
  float drag_per_m = 0.65f;      // quadratic drag c in z'' = kb (u - b) - c |v| v
  float depth_sigma_m = 0.003f;  // measurement noise of one depth sample
  float accel_sigma = 0.001f;    // unmodelled acceleration, m/s^2 per sqrt(Hz)
  float neutral_walk = 0.006f;   // drift of the neutral point, stroke per sqrt(s)
  float neutral_initial = 0.5f;  // first guess of b before anything is learned
  float neutral_initial_sigma = 0.3f;
  float drag_factor_sigma = 0.5f;   // first guess chi = 1 is this uncertain
  float drag_factor_walk = 0.002f;  // drift of chi per sqrt(s)
  float drag_factor_min = 0.3f;     // chi stays within [min, max] of the configured drag
  float drag_factor_max = 3.0f;
  float freeze_top_m = 0.30f;    // no neutral learning while the top is shallower (emergence)
  float float_length_m = 0.60f;  // bottom minus top
};

class DepthEstimator {
 public:
  explicit DepthEstimator(const EstimatorParams& params = EstimatorParams{});

  void setParams(const EstimatorParams& params) { params_ = params; }
  const EstimatorParams& params() const { return params_; }

  // Starts from a measured depth, at rest, with the configured first guess of the neutral point.
  void initialise(float depth_bottom_m);
  // Re-centres depth and velocity on a measurement but keeps the learned neutral point.
  void relocate(float depth_bottom_m);
  bool initialised() const { return initialised_; }
  // What was learned before an ESPA reset: the neutral point with its uncertainty, applied now or
  // at the next initialise().
  void seedNeutral(float b, float sigma);

  // Propagates the model over dt seconds with the syringe at u (believed position).
  void predict(float dt_s, float u);
  // Joseph-form update with one bottom-depth sample. Returns the innovation.
  float correct(float depth_bottom_m);
  // Depth and velocity `horizon_s` ahead with the syringe held at u (latency compensation).
  void forecast(float horizon_s, float u, float& depth_bottom_m, float& velocity_mps) const;

  float depth() const { return x_[0]; }  // bottom, positive down
  float velocity() const { return x_[1]; }
  float neutral() const { return x_[2]; }
  float neutralSigma() const;
  float dragFactor() const { return x_[3]; }
  // The drag the estimator believes in, c * chi (per metre).
  float drag() const { return params_.drag_per_m * x_[3]; }
  float depthSigma() const;

 private:
  EstimatorParams params_;
  static constexpr int kN = 4;
  float x_[kN] = {0.0f, 0.0f, 0.5f, 1.0f};
  float p_[kN][kN] = {};
  bool initialised_ = false;
  bool seeded_ = false;
  float seed_b_ = 0.5f;
  float seed_sigma_ = 0.3f;
};

}  // namespace fs::control
