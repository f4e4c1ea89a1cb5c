// The Monte-Carlo population: floats drawn from every plausible range of physics.md §3, each as
// float-sim parameters (the truth) plus what its team would type into the firmware before GO (the
// configuration a team knows: measured geometry, syringe size, stroke and acceleration of its
// stepper). The drawn truth never reaches the controller.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sim/scenario.h"

namespace fs::bench {

// One drawn parameter's value, by the name the JSON `population` object uses.
struct Drawn {
  const char* name;
  double value;
};

struct FloatCase {
  uint32_t index = 0;
  fs::sim::Scenario scenario;       // truth (float-sim world) + the station's setup commands
  std::vector<Drawn> drawn;         // for the population's ranges
  std::vector<std::string> config;  // CASCADE_SET lines of the team's configuration
};

// Float `index` of the population with seed `seed` (index 0 of seed 1 is not special: see nominal).
FloatCase drawFloat(uint32_t seed, uint32_t index);
// float-sim's default scenario as `float-sim run --go` flies it (no setup commands).
FloatCase nominalFloat();
// The setup commands that select `controller` ("cascade" or "pid") and enter the team's config.
std::vector<std::string> setupFor(const FloatCase& f, const std::string& controller);

}  // namespace fs::bench
