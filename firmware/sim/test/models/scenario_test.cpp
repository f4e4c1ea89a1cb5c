// Scenario files and CLI overrides: every field reachable, bad input rejected with a clear message.
#include "sim/scenario.h"

#include <gtest/gtest.h>

namespace fs::sim {
namespace {

TEST(Scenario, JsonSetsNestedFieldsAndFaults) {
  Scenario sc;
  applyScenarioJson(sc, R"({"seed": 42, "hull": {"mass_kg": 4.71}, "water": {"kind": "salt"},
                          "pool": {"ice_enabled": false}, "radio": {"mac_retries": 2},
                          "faults": [{"kind": "link_drop", "at_s": 60, "duration_s": 20},
                                     {"kind": "lose_steps", "at_s": 90, "value": 500}]})",
                    "test");
  EXPECT_EQ(sc.sim.seed, 42u);
  EXPECT_DOUBLE_EQ(sc.sim.hull.mass_kg, 4.71);
  EXPECT_EQ(sc.sim.water.kind, "salt");
  EXPECT_FALSE(sc.sim.pool.ice_enabled);
  EXPECT_EQ(sc.sim.radio.mac_retries, 2);
  ASSERT_EQ(sc.sim.faults.size(), 2u);
  EXPECT_EQ(sc.sim.faults[1].kind, FaultKind::LoseSteps);
  EXPECT_DOUBLE_EQ(sc.sim.faults[1].value, 500.0);
}

TEST(Scenario, UnknownKeyNamesItAndTheValidOnes) {
  Scenario sc;
  try {
    applyScenarioJson(sc, R"({"hull": {"mas_kg": 4.7}})", "s.json");
    FAIL() << "accepted an unknown key";
  } catch (const ScenarioError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("s.json: unknown parameter 'hull.mas_kg'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("hull.mass_kg"), std::string::npos) << msg;
  }
}

TEST(Scenario, WrongTypesAndValuesAreRejected) {
  Scenario sc;
  EXPECT_THROW(applyScenarioJson(sc, R"({"hull": {"mass_kg": "heavy"}})", "t"), ScenarioError);
  EXPECT_THROW(applyScenarioJson(sc, R"({"water": {"kind": "milk"}})", "t"), ScenarioError);
  EXPECT_THROW(applyScenarioJson(sc, R"({"faults": [{"kind": "meteor", "at_s": 1}]})", "t"), ScenarioError);
  EXPECT_THROW(applyScenarioJson(sc, "{not json", "t"), ScenarioError);
  EXPECT_THROW(applyOverride(sc, "radio.mac_retries=1.5"), ScenarioError);
  EXPECT_THROW(applyOverride(sc, "novalue"), ScenarioError);
}

TEST(Scenario, CliOverridesAndFaultSpecs) {
  Scenario sc;
  applyOverride(sc, "pressure.noise_mbar=0.25");
  applyOverride(sc, "pool.ice_enabled=false");
  applyOverride(sc, "water.kind=salt");
  EXPECT_DOUBLE_EQ(sc.sim.pressure.noise_mbar, 0.25);
  EXPECT_FALSE(sc.sim.pool.ice_enabled);
  EXPECT_EQ(sc.sim.water.kind, "salt");
  const Fault f = parseFaultSpec("lose_steps@90::500");
  EXPECT_EQ(f.kind, FaultKind::LoseSteps);
  EXPECT_DOUBLE_EQ(f.at_s, 90.0);
  EXPECT_DOUBLE_EQ(f.duration_s, 0.0);
  EXPECT_DOUBLE_EQ(f.value, 500.0);
  EXPECT_DOUBLE_EQ(parseFaultSpec("link_drop@60:20").duration_s, 20.0);
  EXPECT_THROW(parseFaultSpec("link_drop"), ScenarioError);
  EXPECT_THROW(parseFaultSpec("link_drop@x"), ScenarioError);
  EXPECT_THROW(parseFaultSpec("tsunami@3"), ScenarioError);
}

TEST(Scenario, EffectiveScenarioRoundTrips) {
  Scenario a;
  applyOverride(a, "hull.air_volume_m3=5e-06");
  a.sim.faults.push_back(parseFaultSpec("espa_reset@120"));
  Scenario b;
  applyScenarioJson(b, scenarioToJson(a), "roundtrip");
  EXPECT_EQ(scenarioToJson(a), scenarioToJson(b));
  EXPECT_DOUBLE_EQ(b.sim.hull.air_volume_m3, 5e-6);
  ASSERT_EQ(b.sim.faults.size(), 1u);
}

}  // namespace
}  // namespace fs::sim
