// The pool as the benchmark needs it, whichever model is behind it: the firmware's HAL view
// (believed stepper steps, Bar02 pressure) and the ground truth used for scoring.
#pragma once

#include <cstdint>
#include <memory>

#include "hal/sensors.h"
#include "hal/stepper.h"

namespace fs::bench {

// What one Monte-Carlo float is, in physical terms shared by both plant models.
struct FloatDraw {
  uint32_t seed = 1;
  double neutral_u = 0.5;       // trim: neutral syringe fraction with the top at 1.5 m, at GO
  double syringe_m3 = 38.9e-6;  // 2 x 60 mL or 2 x 100 mL
  double air0_m3 = 2e-6;        // trapped air at the surface
  double hull_dvdz_m3_per_m = -0.3e-6;
  double thermal_m3 = 0.0;  // neutral drift approached with thermal_tau_s
  double thermal_tau_s = 120.0;
  double water_temp_c = 25.0;
  double cd = 0.9;
  double ca = 0.15;
  double b_lin = 0.0;
  double noise_mbar = 0.15;
  double latency_s = 0.04;
  double zero_residual_mbar = 0.0;
  double stepper_speed_hz = 1500.0;
  double stepper_accel = 6000.0;
  double missed_step_prob = 0.0;  // per step above 80 % of the speed
};

class BenchPlant {
 public:
  virtual ~BenchPlant() = default;
  virtual void step(double dt_s) = 0;
  virtual double physicsStepS() const = 0;
  virtual fs::hal::Stepper& stepper() = 0;
  virtual fs::hal::PressureSensor& pressure() = 0;
  virtual double surfaceZeroMbar() const = 0;  // what the firmware's surface zero reads (in air)
  virtual double time() const = 0;
  virtual double topDepth() const = 0;
  virtual double bottomDepth() const = 0;
  virtual double velocity() const = 0;
  virtual double trueU() const = 0;
  virtual double neutralU(double top_m) const = 0;
  virtual double pistonTravelMm() const = 0;
  virtual uint32_t iceContacts() const = 0;
  virtual double minTopAfterDive() const = 0;
};

enum class PlantModel { Sim, Control };

// Sim: firmware/sim's float_sim_models (Plant + SimStepper + SimBar02). Control: the test plant
// firmware/test/support/control_plant.
std::unique_ptr<BenchPlant> makePlant(PlantModel model, const FloatDraw& draw);
bool simPlantAvailable();

}  // namespace fs::bench
