// The float in the pool for depth-control tests: a thin use of float-sim's models (fs::sim::Plant,
// SimStepper, SimBar02; docs/physics.md §2), so tests, float-sim and the control benchmark share one
// physics model. PlantParams names the handful of terms the tests vary; everything else is
// float-sim's default. The stepper and the sensor are the firmware's HAL interfaces.
#pragma once

#include <cstdint>

#include "control/depth_controller.h"
#include "hal/sensors.h"
#include "hal/stepper.h"
#include "sim/actuator.h"
#include "sim/params.h"
#include "sim/plant.h"
#include "sim/sensors.h"

namespace fs::test {

struct PlantParams {
  double syringe_m3 = 38.9e-6;  // full-stroke volume (2 x 60 mL)
  double hull_dvdz_m3_per_m = -0.3e-6;
  double air0_m3 = 2e-6;    // trapped air at the surface
  double thermal_m3 = 0.0;  // neutral drift (volume) approached with time constant thermal_tau_s
  double thermal_tau_s = 120.0;
  double kb_scale = 1.0;  // scales the inertia (dry + added mass) down: authority per stroke up
  double cd = 0.9;
  double stepper_speed_hz = 1500.0;
  double noise_mbar = 0.15;
  double neutral_u = 0.5;  // trim: neutral syringe fraction with the top at 1.5 m
  uint32_t seed = 1;
};

// float-sim's parameters for this float (mass trimmed to neutral_u at 1.5 m).
fs::sim::SimParams simParamsFor(const PlantParams& p);

class ControlPlant {
 public:
  explicit ControlPlant(const PlantParams& params, double start_top_m = 0.0);

  void step(double dt_s);  // actuator, physics and sensor
  // Holds the float still for the Bar02's first conversions (float-sim's sensor has a latency).
  void warmUpSensor();

  fs::hal::Stepper& stepper() { return stepper_; }
  fs::hal::PressureSensor& pressure() { return bar02_; }

  double time() const { return plant_.timeS(); }
  double topDepth() const { return plant_.topDepthM(); }
  double bottomDepth() const { return plant_.bottomDepthM(); }
  double velocity() const { return plant_.velocityMS(); }
  uint32_t iceContacts() const;
  double minTopAfterArm() const { return min_top_; }
  // True neutral syringe fraction with the top at top_m now.
  double neutralU(double top_m) const { return plant_.neutralU(top_m); }
  double atmosphereMbar() const { return sim_.water.atmosphere_mbar; }
  const fs::sim::SimParams& simParams() const { return sim_; }
  // Sensor failure injection: reads fail while set.
  void setSensorFailed(bool failed) { bar02_.setFailing(failed); }

 private:
  fs::sim::SimParams sim_;
  fs::sim::Plant plant_;
  fs::sim::SimStepper stepper_;
  fs::sim::SimBar02 bar02_;
  double min_top_ = 1e9;
};

// What the firmware would hand the controller now: zeroed Bar02 pressure (config density) converted
// to bottom depth, and the believed stepper position as u.
fs::control::ControlInput firmwareInput(ControlPlant& plant, float target_bottom_m);
// One controller tick at the PID period: update, command the stepper, advance the plant 50 ms.
float controlTick(ControlPlant& plant, fs::control::DepthController& controller, float target_bottom_m);

}  // namespace fs::test
