#include "control/estimator.h"

#include <cmath>

namespace fs::control {

namespace {

constexpr int kN = 4;

float acceleration(const EstimatorParams& p, float u, float v, float b, float chi) {
  return p.kb_mps2 * (u - b) - p.drag_per_m * chi * std::fabs(v) * v;
}

float clampf(float v, float lo, float hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

// c = a b^T for kN x kN matrices.
void multiply(const float a[kN][kN], const float b[kN][kN], float c[kN][kN], bool transpose_b) {
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) {
      float sum = 0.0f;
      for (int k = 0; k < kN; ++k) sum += a[i][k] * (transpose_b ? b[j][k] : b[k][j]);
      c[i][j] = sum;
    }
  }
}

}  // namespace

DepthEstimator::DepthEstimator(const EstimatorParams& params) : params_(params) {}

void DepthEstimator::initialise(float depth_bottom_m) {
  x_[0] = depth_bottom_m;
  x_[1] = 0.0f;
  x_[2] = params_.neutral_initial;
  x_[3] = 1.0f;
  for (auto& row : p_) {
    for (float& e : row) e = 0.0f;
  }
  p_[0][0] = params_.depth_sigma_m * params_.depth_sigma_m;
  p_[1][1] = 0.2f * 0.2f;  // at rest on deck, or still rising after an ESPA reset under water
  p_[2][2] = params_.neutral_initial_sigma * params_.neutral_initial_sigma;
  p_[3][3] = params_.drag_factor_sigma * params_.drag_factor_sigma;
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
    for (int i = 0; i < kN; ++i) p_[2][i] = p_[i][2] = 0.0f;
    p_[2][2] = sigma * sigma;
  }
}

void DepthEstimator::relocate(float depth_bottom_m) {
  const float b = x_[2];
  const float chi = x_[3];
  const float pbb = p_[2][2];
  const float pcc = p_[3][3];
  initialise(depth_bottom_m);
  x_[2] = b;
  x_[3] = chi;
  p_[2][2] = pbb;
  p_[3][3] = pcc;
}

void DepthEstimator::predict(float dt, float u) {
  if (!initialised_ || !(dt > 0.0f)) return;
  const EstimatorParams& p = params_;
  const float v = x_[1];
  const float a = acceleration(p, u, v, x_[2], x_[3]);
  x_[0] += v * dt + 0.5f * a * dt * dt;
  x_[1] += a * dt;

  // Jacobian of the discrete step.
  const float dadv = -2.0f * p.drag_per_m * x_[3] * std::fabs(v);
  const float dadb = -p.kb_mps2;
  const float dadchi = -p.drag_per_m * std::fabs(v) * v;
  const float h = 0.5f * dt * dt;
  const float f[kN][kN] = {{1.0f, dt + dadv * h, dadb * h, dadchi * h},
                           {0.0f, 1.0f + dadv * dt, dadb * dt, dadchi * dt},
                           {0.0f, 0.0f, 1.0f, 0.0f},
                           {0.0f, 0.0f, 0.0f, 1.0f}};
  float fp[kN][kN];
  multiply(f, p_, fp, false);
  multiply(fp, f, p_, true);
  // White acceleration noise (continuous) and random walks on the neutral point and drag factor.
  const float qa = p.accel_sigma * p.accel_sigma;
  p_[0][0] += qa * dt * dt * dt / 3.0f;
  p_[0][1] += qa * dt * dt / 2.0f;
  p_[1][0] += qa * dt * dt / 2.0f;
  p_[1][1] += qa * dt;
  p_[2][2] += p.neutral_walk * p.neutral_walk * dt;
  p_[3][3] += p.drag_factor_walk * p.drag_factor_walk * dt;
}

float DepthEstimator::correct(float z) {
  if (!initialised_) {
    initialise(z);
    return 0.0f;
  }
  const float r = params_.depth_sigma_m * params_.depth_sigma_m;
  const float innovation = z - x_[0];
  const float s = p_[0][0] + r;
  float k[kN];
  for (int i = 0; i < kN; ++i) k[i] = p_[i][0] / s;
  // Near the surface emergence makes the model wrong: keep the neutral point and drag as learned below.
  const float top = x_[0] - params_.float_length_m;
  if (top < params_.freeze_top_m) k[2] = k[3] = 0.0f;
  for (int i = 0; i < kN; ++i) x_[i] += k[i] * innovation;
  x_[3] = clampf(x_[3], params_.drag_factor_min, params_.drag_factor_max);

  // Joseph form (I - K H) P (I - K H)^T + K R K^T stays valid for the suboptimal frozen gain.
  float a[kN][kN];
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) a[i][j] = (i == j ? 1.0f : 0.0f) - (j == 0 ? k[i] : 0.0f);
  }
  float ap[kN][kN];
  multiply(a, p_, ap, false);
  multiply(ap, a, p_, true);
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) p_[i][j] += k[i] * r * k[j];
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
    const float a = acceleration(params_, u, v, x_[2], x_[3]);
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
