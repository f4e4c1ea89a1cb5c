// What the float draws from its battery, and the battery's voltage under that load (docs/power.md):
//   boards   ESPA's board (ESP32 listening on ESP-NOW, Bar02, TOF, LED) behind its regulator
//   driver   DRV8825 quiescent current while awake (SLEEP and RESET held high)
//   coils    outputs enabled (holding or moving, full step): both phases at 71 % of the current limit,
//            I^2 (R_coil + R_ds) of copper and switch loss drawn from the battery through the chopper
//   work     moving: the plunger force times its speed through screw and gearbox; emptying pushes
//            against the water's gauge pressure on the syringes, filling is helped by it
// The battery sags by I * R_internal. A chopper draws power, not current, so the load current depends
// on the voltage: steady() solves the two together.
#pragma once

#include <string>

#include "sim/params.h"

namespace fs::sim {

struct PowerState {
  bool outputs_enabled = false;
  double plunger_m_s = 0.0;        // signed: > 0 fills the syringes (u rises), < 0 empties them
  double gauge_pressure_pa = 0.0;  // water pressure over atmosphere at the syringes' ports
};

class PowerModel {
 public:
  PowerModel(const PowerParams& power, const ActuatorParams& actuator) : p_(power), a_(actuator) {}

  // Current out of the battery in A at battery voltage `volts`.
  double currentA(const PowerState& s, double volts) const;
  // Plunger force the screw must deliver (N, >= 0) and the syringes' piston area (m^2).
  double plungerForceN(const PowerState& s) const;
  double pistonAreaM2() const;
  // Plunger speed (m/s) at a stepper rate in full steps per second.
  double plungerSpeedMS(double steps_per_s) const { return steps_per_s / a_.steps_per_mm / 1000.0; }

  struct Steady {
    double current_a;
    double volts;
  };
  // The current and the sagging battery voltage that agree, from open-circuit `open_v` through
  // `internal_ohm`.
  Steady steady(const PowerState& s, double open_v, double internal_ohm) const;

 private:
  PowerParams p_;
  ActuatorParams a_;
};

// The model's steady figures for POWER_TEST on the deck (float held at pool.initial_top_depth_m, a
// fresh battery, stroke at `speed_hz`): waiting, holding, filling and emptying, each with its current
// (A) and battery voltage, as JSON (`float-sim --print-power-model`; the end-to-end test compares the
// firmware's measured figures with these).
std::string powerModelJson(const SimParams& p, double speed_hz);

}  // namespace fs::sim
