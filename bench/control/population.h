// The Monte-Carlo population: floats drawn from the plausible ranges of physics.md §2–3, and what
// their firmware is told about them (only what a team knows: syringe size and stepper speed).
#pragma once

#include <cstdint>

#include "bench_plant.h"
#include "control/cascade_params.h"

namespace fs::bench {

FloatDraw drawFloat(uint32_t seed);
// The cascade's parameters for this float: defaults, with kb from the fitted syringes and the stroke
// time from the configured stepper speed.
fs::control::CascadeParams cascadeParamsFor(const FloatDraw& f);

}  // namespace fs::bench
