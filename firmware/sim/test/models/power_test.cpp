// The float's current draw (sim/power.h, docs/power.md): what each term adds and which way the
// water's pressure on the syringes pushes.
#include "sim/power.h"

#include <gtest/gtest.h>

namespace fs::sim {
namespace {

constexpr double kV = 12.0;

TEST(PowerModel, WaitingIsTheBoardsAndTheAwakeDriver) {
  const PowerParams p;
  const PowerModel m(p, ActuatorParams{});
  EXPECT_DOUBLE_EQ(m.currentA(PowerState{}, kV), p.boards_a + p.driver_quiescent_a);
}

TEST(PowerModel, HoldingAddsTheCoilsCopperAndSwitchLossAtTheBatteryVoltage) {
  const PowerParams p;
  const PowerModel m(p, ActuatorParams{});
  PowerState hold;
  hold.outputs_enabled = true;
  const double coil_w = p.phase_current_a * p.phase_current_a * (p.coil_ohm + p.driver_ohm);
  EXPECT_NEAR(m.currentA(hold, kV) - m.currentA(PowerState{}, kV), coil_w / kV, 1e-12);
  EXPECT_GT(m.currentA(hold, 10.0), m.currentA(hold, 12.0)) << "a chopper draws power, not current";
}

TEST(PowerModel, EmptyingPushesAgainstTheWaterAndFillingIsHelpedByIt) {
  const PowerParams p;
  const ActuatorParams a;
  const PowerModel m(p, a);
  const double v = m.plungerSpeedMS(1500.0);
  EXPECT_NEAR(v, 1500.0 / a.steps_per_mm / 1000.0, 1e-15);
  EXPECT_NEAR(m.pistonAreaM2(), 11.1e-4, 0.05e-4) << "2 x 60 mL over 35 mm (docs/physics.md 2.7)";
  PowerState fill, empty;
  fill.outputs_enabled = empty.outputs_enabled = true;
  fill.plunger_m_s = v;
  empty.plunger_m_s = -v;
  EXPECT_DOUBLE_EQ(m.currentA(fill, kV), m.currentA(empty, kV)) << "in air only friction loads the screw";
  fill.gauge_pressure_pa = empty.gauge_pressure_pa = 30e3;  // 3.1 m down
  EXPECT_NEAR(m.plungerForceN(empty), p.plunger_friction_n + 30e3 * m.pistonAreaM2(), 1e-9);
  EXPECT_NEAR(m.plungerForceN(fill), 0.0, 1e-9) << "34 N of water beat 25 N of friction";
  PowerState hold;
  hold.outputs_enabled = true;
  const double work_a = m.plungerForceN(empty) * v / (p.screw_efficiency * p.gear_efficiency) / kV;
  EXPECT_NEAR(m.currentA(empty, kV) - m.currentA(hold, kV), work_a, 1e-12);
  EXPECT_DOUBLE_EQ(m.currentA(fill, kV), m.currentA(hold, kV));
}

TEST(PowerModel, SteadyStateAgreesWithTheSagItCauses) {
  const PowerModel m(PowerParams{}, ActuatorParams{});
  PowerState hold;
  hold.outputs_enabled = true;
  const PowerModel::Steady st = m.steady(hold, 12.6, 0.15);
  EXPECT_NEAR(st.volts, 12.6 - st.current_a * 0.15, 1e-9);
  EXPECT_NEAR(st.current_a, m.currentA(hold, st.volts), 1e-9);
}

}  // namespace
}  // namespace fs::sim
