#include "control/failsafe.h"

namespace fs::control {

float failsafeSinkU(const CascadeParams& p, const DepthEstimator& e) {
  const float learned = e.initialised() ? e.neutral() : p.neutral_initial;
  const float b = learned > p.neutral_initial ? learned : p.neutral_initial;
  const float u = b + p.failsafe_heavy;
  return u < p.u_min ? p.u_min : (u > p.u_max ? p.u_max : u);
}

}  // namespace fs::control
