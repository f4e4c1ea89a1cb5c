#include "control/estimator.h"

#include <cmath>

namespace fs::control {

namespace {

float acceleration(const EstimatorParams& p, float u, float v, float b) {
  return p.kb_mps2 * (u - b) - p.drag_per_m * std::fabs(v) * v;
}

}  // namespace

DepthEstimator::DepthEstimator(const EstimatorParams& params) : params_(params) {}

void DepthEstimator::initialise(float depth_bottom_m) {
  x_[0] = depth_bottom_m;
  x_[1] = 0.0f;
  x_[2] = params_.neutral_initial;
  for (auto& row : p_) {
    for (float& e : row) e = 0.0f;
  }
  p_[0][0] = params_.depth_sigma_m * params_.depth_sigma_m;
  p_[1][1] = 0.2f * 0.2f;  // at rest on deck, or still rising after an ESPA reset under water
  p_[2][2] = params_.neutral_initial_sigma * params_.neutral_initial_sigma;
  if (seeded_) {
    x_[2] = seed_b_;
    p_[2][2] = seed_sigma_ * seed_sigma_;
  }
  initialised_ = true;
}

void DepthEstimator::seedNeutral(float b, float sigma) {
  seeded_ = true;
  seed_b_ = b;
  seed_sigma_ = sigma;
  if (initialised_) {
    x_[2] = b;
    p_[2][1] = p_[1][2] = p_[2][0] = p_[0][2] = 0.0f;
    p_[2][2] = sigma * sigma;
  }
}

void DepthEstimator::relocate(float depth_bottom_m) {
  const float b = x_[2];
  const float pbb = p_[2][2];
  initialise(depth_bottom_m);
  x_[2] = b;
  p_[2][2] = pbb;
}

void DepthEstimator::predict(float dt, float u) {
  if (!initialised_ || !(dt > 0.0f)) return;
  const EstimatorParams& p = params_;
  const float v = x_[1];
  const float a = acceleration(p, u, v, x_[2]);
  x_[0] += v * dt + 0.5f * a * dt * dt;
  x_[1] += a * dt;

  // Jacobian of the discrete step.
  const float dadv = -2.0f * p.drag_per_m * std::fabs(v);
  const float dadb = -p.kb_mps2;
  const float f[3][3] = {{1.0f, dt + 0.5f * dadv * dt * dt, 0.5f * dadb * dt * dt},
                         {0.0f, 1.0f + dadv * dt, dadb * dt},
                         {0.0f, 0.0f, 1.0f}};
  float fp[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      fp[i][j] = f[i][0] * p_[0][j] + f[i][1] * p_[1][j] + f[i][2] * p_[2][j];
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      p_[i][j] = fp[i][0] * f[j][0] + fp[i][1] * f[j][1] + fp[i][2] * f[j][2];
    }
  }
  // White acceleration noise (continuous) and a random walk on the neutral point.
  const float qa = p.accel_sigma * p.accel_sigma;
  p_[0][0] += qa * dt * dt * dt / 3.0f;
  p_[0][1] += qa * dt * dt / 2.0f;
  p_[1][0] += qa * dt * dt / 2.0f;
  p_[1][1] += qa * dt;
  p_[2][2] += p.neutral_walk * p.neutral_walk * dt;
}

float DepthEstimator::correct(float z) {
  if (!initialised_) {
    initialise(z);
    return 0.0f;
  }
  const float r = params_.depth_sigma_m * params_.depth_sigma_m;
  const float innovation = z - x_[0];
  const float s = p_[0][0] + r;
  float k[3] = {p_[0][0] / s, p_[1][0] / s, p_[2][0] / s};
  // Near the surface emergence makes the model wrong: keep the neutral point as learned below.
  const float top = x_[0] - params_.float_length_m;
  if (top < params_.freeze_top_m) k[2] = 0.0f;
  for (int i = 0; i < 3; ++i) x_[i] += k[i] * innovation;

  // Joseph form (I - K H) P (I - K H)^T + K R K^T stays valid for the suboptimal frozen gain.
  float a[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) a[i][j] = (i == j ? 1.0f : 0.0f) - (j == 0 ? k[i] : 0.0f);
  }
  float ap[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      ap[i][j] = a[i][0] * p_[0][j] + a[i][1] * p_[1][j] + a[i][2] * p_[2][j];
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      p_[i][j] = ap[i][0] * a[j][0] + ap[i][1] * a[j][1] + ap[i][2] * a[j][2] + k[i] * r * k[j];
    }
  }
  return innovation;
}

void DepthEstimator::forecast(float horizon_s, float u, float& z, float& v) const {
  z = x_[0];
  v = x_[1];
  if (!(horizon_s > 0.0f)) return;
  // Two half steps are plenty for a latency of a few ticks.
  const float h = 0.5f * horizon_s;
  for (int i = 0; i < 2; ++i) {
    const float a = acceleration(params_, u, v, x_[2]);
    z += v * h + 0.5f * a * h * h;
    v += a * h;
  }
}

float DepthEstimator::neutralSigma() const {
  return std::sqrt(p_[2][2] > 0.0f ? p_[2][2] : 0.0f);
}
float DepthEstimator::depthSigma() const {
  return std::sqrt(p_[0][0] > 0.0f ? p_[0][0] : 0.0f);
}

}  // namespace fs::control
