// The Monte-Carlo population: floats drawn from every plausible range of docs/physics.md §3, each as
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

// A float's truth before float-sim parameters are derived (defaults: float-sim's default float, with
// the stepper at the firmware's default speed).
struct FloatTruth {
  uint64_t seed = 1;
  double diameter_m = 0.10, length_m = 0.60, volume_m3 = 4.70e-3;
  double cd = 0.9, linear_drag = 0.0, ca = 0.15, current_sigma = 0.0;
  double syringe_m3 = 38.9e-6, air_m3 = 2e-6, compression = -0.3e-6;
  double water_c = 25.0, thermal_m3 = 0.0, thermal_tau_s = 120.0;
  double pool_m = 4.0, ice_m = 0.0;
  double speed_hz = 1496.0, accel = 6000.0, miss = 0.0;
  double rate_hz = 20.0, latency_s = 0.04, noise_mbar = 0.15, port_top_m = 0.02;
  double freeboard_m = 0.002, neutral_u = 0.5;
  // The density the team enters for its pool (fresh water at a temperature it guesses), independent
  // of the true water temperature.
  double firmware_rho = 997.0;
  // The venue's true water density (0: fresh water at water_c). The float is trimmed in it.
  double water_density = 0.0;
};
FloatCase makeFloat(const FloatTruth& truth);

// The population's ranges, shared by the draw and the corner floats (corners_test.cpp):
// the displaced volume of a hull that fills `fill` of the cylinder d x length (0.80..1.00 drawn), and
// the linear drag of a hull of diameter d at `share` (0..1) of the population's most (0.3 N s/m at a
// 125 mm hull, scaled with the frontal area).
double hullVolume(double diameter_m, double length_m, double fill);
double linearDrag(double diameter_m, double share);

// Float `index` of the population with seed `seed` (index 0 of seed 1 is not special: see nominal).
FloatCase drawFloat(uint32_t seed, uint32_t index);
// The same ranges in World Championship water (issue 21): EGADS salt solution of true specific
// gravity 1.020-1.030, the team's setting 1.025 (water_kg_m3 1025), the float trimmed in that water.
FloatCase drawWorldChampionshipFloat(uint32_t seed, uint32_t index);
// float-sim's default scenario as `float-sim run --go` flies it (no setup commands).
FloatCase nominalFloat();
// The setup commands that select `controller` ("cascade" or "pid") and enter the team's config.
std::vector<std::string> setupFor(const FloatCase& f, const std::string& controller);

}  // namespace fs::bench
