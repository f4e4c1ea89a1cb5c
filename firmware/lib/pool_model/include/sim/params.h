// Every parameter of the simulated pool, float, sensors and radio, with docs/physics.md §3's defaults.
// Units are in the names. Scenario files and CLI flags reach these fields by their dotted path
// (see scenario.h), so nothing here is hard-wired into the models.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "config.h"

namespace fs::sim {

struct HullParams {
  double length_m = config::FLOAT_LENGTH_M;  // shared with the firmware's judge-depth geometry
  double diameter_m = 0.10;
  double volume_full_m3 = 4.70e-3;        // displaced volume with syringes full (u = 1), at the surface
  double mass_kg = 4.707;                 // dry mass: neutral near u = 0.5 at 1.5 m with the defaults
  double compression_m3_per_m = -0.3e-6;  // (dV/dz)_hull < 0: heavier when deeper
  double air_volume_m3 = 2e-6;            // free gas at the surface, compressed by Boyle's law
  double thermal_alpha_per_k = 1.8e-4;    // volumetric expansion of the hull
  double initial_temperature_c = 25.0;    // hull temperature at t = 0 (air side); = water: no drift
  double thermal_tau_s = 120.0;           // hull temperature relaxes to the water with this time constant
};

struct HydroParams {
  double drag_coefficient = 0.9;  // axial, frontal area
  double added_mass_coefficient = 0.15;
  double linear_drag_n_s_per_m = 0.0;
  // Wave-making (radiation) damping while the hull pierces the waterline; without it quadratic drag
  // leaves the 77 N/m surface spring ringing for minutes.
  double surface_damping_n_s_per_m = 5.0;
  double current_sigma_m_s = 0.0;  // vertical water velocity, Ornstein-Uhlenbeck
  double current_tau_s = 5.0;
};

struct WaterParams {
  std::string kind = "fresh";  // "fresh" (997.07 kg/m^3 at 25 C) or "salt" (1023.3 kg/m^3 at 25 C)
  double density_kg_m3 = 0.0;  // > 0 overrides `kind` (value at temperature_c)
  double temperature_c = 25.0;
  double density_per_k = -0.256;
  double atmosphere_mbar = 1013.25;
  double reference_temperature_c = 25.0;  // where the thermal-expansion term is zero
};

struct PoolParams {
  double depth_m = 4.0;
  bool ice_enabled = true;
  double ice_depth_m = 0.0;             // underside of the sheet
  double ice_arm_top_depth_m = 0.5;     // the sheet is over the float once it has dived this deep
  bool ice_clear_after_mission = true;  // recovery: no sheet after the last hold or once back with data
  double contact_stiffness_n_per_m = 3000.0;
  double contact_damping_n_s_per_m = 60.0;
  double initial_top_depth_m = -0.002;  // float resting in the deployment hole
  // Someone holds the float at initial_top_depth_m (boot, homing, pre-mission commands) until the
  // mission starts (GO accepted), or until release_at_s if that is >= 0.
  bool held_until_mission = true;
  double release_at_s = -1.0;
};

struct ActuatorParams {
  double syringe_volume_m3 = 38.9e-6;  // 2 x 60 mL, full stroke
  double travel_mm = config::TRAVEL_MM;
  double steps_per_mm = config::STEPS_PER_MM;
  double back_stop_mm = -12.0;        // hard stop behind home (piston fully in, TOF ~87 mm)
  double front_stop_mm = 35.5;        // hard stop at full extension
  double initial_position_mm = 12.0;  // where the piston is at power-up (the firmware does not know)
  double max_speed_hz = 2940.0;       // faster requests lose every excess step (pull-out)
  double miss_probability = 0.0;      // per step while above miss_speed_fraction of max_speed_hz
  double miss_speed_fraction = 0.8;
  double tof_home_mm = 75.0;  // TOF reading with the piston at home (x = 0)
  double tof_noise_mm = 1.0;
  double tof_dropout_probability = 0.0;
  double tof_rate_hz = 15.0;
};

struct PressureParams {
  double rate_hz = 20.0;
  double latency_s = 0.04;
  double noise_mbar = 0.15;
  double quantum_mbar = 0.01;
  double bias_mbar = 0.0;
  double port_below_top_m = config::FLOAT_TOP_TO_SENSOR_M;
  double max_mbar = 2000.0;  // 02BA linear ADC limit
};

struct BatteryParams {
  double full_v = 12.6;
  double drain_v_per_h = 0.2;
  double internal_ohm = 0.15;
  double noise_mv = 3.0;
};

// What the float draws from the battery (docs/power.md states the model and its sources). Currents
// are at the battery, after the boards' regulator; the stepper's power is what its driver turns into
// heat and work, divided by the battery voltage.
struct PowerParams {
  double boards_a = 0.060;            // ESPA board: ESP32 with ESP-NOW listening, Bar02, TOF, LED
  double driver_quiescent_a = 0.005;  // DRV8825 VM supply current, awake (SLEEP held high)
  double phase_current_a = 1.0;       // DRV8825 current limit (Vref) per phase
  double coil_ohm = 1.65;             // stepper phase resistance
  double driver_ohm = 0.4;            // DRV8825 high + low side on-resistance in a coil's path
  double plunger_friction_n = 25.0;   // both syringes' plungers and seals (10-40 N)
  double screw_efficiency = 0.4;      // lead screw
  double gear_efficiency = 0.8;       // planetary gearbox
  double noise_ma = 0.5;              // INA219 current reading noise (1 sigma)
};

struct RadioParams {
  double antenna_above_top_m = config::ANTENNA_ABOVE_TOP_M;
  double latency_ms = 2.0;
  double loss_rate = 0.02;     // per transmission attempt, antenna clear
  int mac_retries = 5;         // driver retransmissions before reporting Failed
  double burst_per_min = 0.0;  // outages (all frames lost), Poisson
  double burst_mean_s = 2.0;
  double rssi_clear_dbm = -48.0;  // antenna fully out of the water
  double rssi_edge_dbm = -88.0;   // tip just at the waterline
  double rssi_noise_db = 1.5;
  double edge_loss_height_m = 0.02;  // extra loss while less than this much antenna is clear
};

struct LoopParams {
  int physics_step_us = 1000;
  int app_tick_ms = 5;
  double truth_sample_s = 0.1;  // ground-truth trace period (CSV, judge)
};

enum class FaultKind {
  LinkDrop,
  SerialClose,
  EspaReset,
  PressureStick,
  LoseSteps,
  BatterySag,
  PressureInvalid,
  TofDropout,
  Retrieve,  // the team's ROV brings the float up and holds it at the surface (after a safe park)
  // ESPA loses power in the middle of its next float-profile write (NVS keys fp_*): the slot keeps the
  // first VALUE bytes of the new record over its old bytes, and ESPA reboots (issue 21).
  ProfilePowerCut
};

struct Fault {
  FaultKind kind = FaultKind::LinkDrop;
  double at_s = 0.0;        // simulated time since start
  double duration_s = 0.0;  // 0: for the rest of the run (link, serial, pressure, battery)
  double value = 0.0;       // LoseSteps: steps; BatterySag: volts; ProfilePowerCut: bytes written
};

const char* faultName(FaultKind kind);
bool parseFaultKind(const std::string& name, FaultKind& out);

struct SimParams {
  uint64_t seed = 1;
  HullParams hull;
  HydroParams hydro;
  WaterParams water;
  PoolParams pool;
  ActuatorParams actuator;
  PressureParams pressure;
  BatteryParams battery;
  PowerParams power;
  RadioParams radio;
  LoopParams loop;
  std::vector<Fault> faults;

  double waterDensity() const;  // at the water temperature
  double frontalArea() const;
};

}  // namespace fs::sim
