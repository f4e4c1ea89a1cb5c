// The one fail-safe rule under ice (physics.md 5.5): blind, the float must sink slowly, never rise.
// Used by the cascade when its depth goes stale and by ESPA for a blind or parked float
// (Context::safeSinkU), so both put the syringe at the same place.
#pragma once

#include "control/cascade_params.h"
#include "control/estimator.h"

namespace fs::control {

// failsafe_heavy heavier than the neutral point, taken as the heavier of the learned estimate (when
// the estimator has one) and the configured neutral_initial: an estimate that drifted with the
// failing sensor must not be what lets the float rise. Clamped to [u_min, u_max].
float failsafeSinkU(const CascadeParams& p, const DepthEstimator& e);

}  // namespace fs::control
