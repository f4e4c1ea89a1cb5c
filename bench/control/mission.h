// The MATE Task 4.1 mission flown against the control plant: GO at the surface, then per profile a
// descent to 2.5 m (bottom) and an ascent to 0.40 m (top), each ending after its 30 s hold (by the
// firmware's measured depth) or at its timeout. The controller
// sees only what the firmware sees: zeroed Bar02 pressure converted to bottom depth and the believed
// stepper position. Scoring uses the true plant state.
#pragma once

#include <cstdint>
#include <cstdio>

#include "bench_plant.h"
#include "control/depth_controller.h"

namespace fs::bench {

struct MissionRules {
  int profiles = 2;
  double deep_bottom_m = 2.50;
  double shallow_top_m = 0.40;
  double tolerance_m = 0.33;
  double hold_s = 30.0;
  // The sequencer starts counting a hold once the measured depth is this close to the target (then
  // it must stay inside the band for hold_s): mission::Plan::capture_m.
  double capture_m = 0.06;
  double descent_timeout_s = 180.0;
  double ascent_timeout_s = 120.0;
  double tick_s = 0.05;              // controller tick (PID_PERIOD_MS)
  double stepper_speed_hz = 1500.0;  // the firmware's configured stepper speed and acceleration
  double stepper_accel = 6000.0;
  double settle_before_go_s = 5.0;
  float min_retarget_frac = 0.001f;  // the seed's stepper retarget threshold
  std::FILE* trace = nullptr;        // optional CSV of every tick (t, phase, depths, u)
};

struct HoldWindow {
  bool completed = false;
  double rms_m = 0.0;  // true depth error over the 30 s window (the reference point of that hold)
  double max_m = 0.0;
  bool true_in_band = false;  // the true depth, not only the measured one, stayed in band
};

struct MissionResult {
  HoldWindow holds[8];  // descent, ascent per profile
  int hold_count = 0;
  bool pass = false;
  uint32_t contacts = 0;        // ice/surface contact events after the first dive
  double mission_time_s = 0.0;  // GO to the end of the last phase
  double piston_travel_mm = 0.0;
  double min_top_m = 0.0;
};

// Flown by the firmware's own fs::mission::Sequencer (lib/mission), as ESPA runs it: holds counted
// from capture (capture_m), 7 judge rows per hold. Stops at the end of the last shallow hold (the
// recovery wait is not flown).
MissionResult flyMission(BenchPlant& plant, fs::control::DepthController& controller,
                         const MissionRules& rules = MissionRules{});

}  // namespace fs::bench
