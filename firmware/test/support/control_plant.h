// A faithful heave model of the float for depth-control tests and the control benchmark
// (physics.md §2): syringe displacement, hull compression, trapped air (Boyle), thermal drift,
// temperature-dependent water density, quadratic + linear drag, added mass, emergence, the ice plane
// and the pool bottom as spring-dampers; a trapezoidal stepper whose true position can miss steps
// while the firmware believes it moved; a Bar02-like pressure sensor with noise, quantisation,
// zeroing residual and latency. The stepper and the sensor are the firmware's HAL interfaces.
#pragma once

#include <cstdint>
#include <random>

#include "control/depth_controller.h"
#include "hal/sensors.h"
#include "hal/stepper.h"

namespace fs::test {

struct PlantParams {
  // Hull.
  double diameter_m = 0.10;
  double length_m = 0.60;
  double v_full_m3 = 4.70e-3;  // displaced volume with the syringes full (u = 1)
  double mass_kg = 4.707;      // see trimMassForNeutral
  double cd = 0.9;
  double ca = 0.15;
  double b_lin = 0.0;  // N s/m
  // Buoyancy disturbances.
  double syringe_m3 = 38.9e-6;  // full-stroke volume (2 x 60 mL)
  double hull_dvdz_m3_per_m = -0.3e-6;
  double air0_m3 = 2e-6;    // trapped air at the surface
  double thermal_m3 = 0.0;  // volume change approached with time constant thermal_tau_s
  double thermal_tau_s = 120.0;
  double water_temp_c = 25.0;
  // Pool.
  double pool_depth_m = 4.0;
  double ice_top_m = 0.0;
  double ice_arm_top_m = 0.10;  // ice active once the top has been this deep (deployment hole)
  double contact_k = 3000.0;
  double contact_c = 60.0;
  // Actuator (steps are full steps; u = steps / max_steps).
  double stepper_speed_hz = 1500.0;
  double stepper_accel = 6000.0;
  int32_t max_steps = 23494;
  double missed_step_prob = 0.0;  // per step while above 80 % of the speed
  // Sensor.
  double noise_mbar = 0.15;
  double quant_mbar = 0.01;
  double latency_s = 0.04;
  double zero_residual_mbar = 0.0;
  double port_below_top_m = 0.02;
  double sample_period_s = 0.05;
  double p_atm_mbar = 1013.25;
  uint32_t seed = 1;
};

double waterDensity(double temp_c);
// Sets mass_kg so that the float is neutral at syringe fraction u with its top at top_depth_m.
void trimMassForNeutral(PlantParams& p, double u, double top_depth_m);

class ControlPlant {
 public:
  explicit ControlPlant(const PlantParams& params, double start_top_m = 0.0);

  void step(double dt_s);  // physics, actuator and sensor sampling

  fs::hal::Stepper& stepper() { return stepper_; }
  fs::hal::PressureSensor& pressure() { return sensor_; }

  double time() const { return t_; }
  double topDepth() const { return z_; }
  double bottomDepth() const { return z_ + p_.length_m; }
  double velocity() const { return v_; }
  double trueU() const { return steps_true_ / p_.max_steps; }
  double believedU() const { return steps_bel_ / p_.max_steps; }
  double pistonTravelMm() const { return travel_steps_ / 671.25; }
  bool iceActive() const { return ice_active_; }
  uint32_t iceContacts() const { return contacts_; }
  bool inContact() const { return in_contact_; }
  double minTopAfterArm() const { return min_top_; }
  // True neutral syringe fraction with the top at top_m at the current time.
  double neutralU(double top_m) const;
  const PlantParams& params() const { return p_; }
  // Displaced volume (m^3) with the top at top_m, true syringe fraction u, at time t.
  double displacedVolume(double top_m, double u, double t) const;
  // Sensor failure injection: reads fail while set.
  void setSensorFailed(bool failed) { sensor_failed_ = failed; }

 private:
  class Stepper : public fs::hal::Stepper {
   public:
    explicit Stepper(ControlPlant& plant) : plant_(plant) {}
    void setSpeedHz(uint32_t hz) override { plant_.speed_hz_ = hz; }
    void setAcceleration(uint32_t a) override { plant_.accel_ = a; }
    void moveTo(int32_t position) override { plant_.target_steps_ = position; }
    void forceStop() override;
    bool isRunning() const override;
    int32_t position() const override { return static_cast<int32_t>(plant_.steps_bel_); }
    void setPosition(int32_t position) override { plant_.steps_bel_ = position; }
    void enableOutputs() override { plant_.enabled_ = true; }
    void disableOutputs() override { plant_.enabled_ = false; }

   private:
    ControlPlant& plant_;
  };
  class Sensor : public fs::hal::PressureSensor {
   public:
    explicit Sensor(ControlPlant& plant) : plant_(plant) {}
    bool read(float& pressure_mbar, float& temperature_c) override;

   private:
    ControlPlant& plant_;
  };

  void stepActuator(double dt);
  void sample();

  PlantParams p_;
  Stepper stepper_;
  Sensor sensor_;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  double t_ = 0.0;
  double z_ = 0.0;  // top depth
  double v_ = 0.0;
  double m_eff_ = 0.0;
  // Actuator.
  double steps_bel_ = 0.0;
  double steps_true_ = 0.0;
  double step_v_ = 0.0;
  int32_t target_steps_ = 0;
  double speed_hz_ = 0.0;
  double accel_ = 0.0;
  bool enabled_ = true;
  double travel_steps_ = 0.0;
  // Ice.
  bool ice_active_ = false;
  bool in_contact_ = false;
  uint32_t contacts_ = 0;
  double min_top_ = 1e9;
  bool dived_ = false;
  // Sensor: history ring of top depth for the latency, latest converted sample.
  static constexpr int kHistory = 256;
  double history_[kHistory] = {};
  int history_head_ = 0;
  double history_dt_ = 0.002;
  double next_sample_t_ = 0.0;
  double sample_mbar_ = 0.0;
  bool has_sample_ = false;
  bool sensor_failed_ = false;
};

// What the firmware would hand the controller now: zeroed Bar02 pressure (config density) converted
// to bottom depth, and the believed stepper position as u.
fs::control::ControlInput firmwareInput(ControlPlant& plant, float target_bottom_m);
// One controller tick at the PID period: update, command the stepper, advance the plant 50 ms.
float controlTick(ControlPlant& plant, fs::control::DepthController& controller, float target_bottom_m);

}  // namespace fs::test
