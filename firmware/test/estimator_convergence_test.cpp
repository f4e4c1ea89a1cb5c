// The neutral-point estimate converges from a wrong first guess while the cascade holds depth.
#include <gtest/gtest.h>

#include <cmath>

#include "control/cascade_controller.h"
#include "support/control_plant.h"

namespace {

using fs::control::CascadeController;
using fs::control::CascadeParams;
using fs::control::ControlInput;
using fs::test::ControlPlant;
using fs::test::PlantParams;

using fs::test::controlTick;
using fs::test::firmwareInput;

TEST(EstimatorConvergence, LearnsTheNeutralPointFromAWrongGuessWithinOneMinute) {
  PlantParams p;
  p.seed = 7;
  p.air0_m3 = 5e-6;
  p.neutral_u = 0.62;          // float needs 62 % of the stroke to be neutral
  ControlPlant plant(p, 1.5);  // already under water, at rest, syringe empty
  CascadeParams params;
  params.neutral_initial = 0.35f;  // 10 mL wrong
  CascadeController c(params);
  const float target = 1.5f + static_cast<float>(fs::config::FLOAT_LENGTH_M);
  plant.warmUpSensor();
  c.reset(firmwareInput(plant, target));
  ASSERT_NEAR(c.estimator().neutral(), 0.35f, 1e-6f);

  double converged_at = -1.0;
  while (plant.time() < 120.0) {
    controlTick(plant, c, target);
    const double truth = plant.neutralU(plant.topDepth());
    if (std::fabs(c.estimator().neutral() - truth) < 0.01) {
      if (converged_at < 0.0) converged_at = plant.time();
    } else {
      converged_at = -1.0;  // must stay converged
    }
  }
  ASSERT_GE(converged_at, 0.0) << "neutral estimate " << c.estimator().neutral() << " vs true "
                               << plant.neutralU(plant.topDepth());
  EXPECT_LT(converged_at, 60.0);
  // And the hold is on target once it knows the float.
  EXPECT_NEAR(plant.bottomDepth(), target, 0.03);
}

TEST(EstimatorConvergence, TracksAThermalDriftOfThreeMillilitres) {
  PlantParams p;
  p.seed = 3;
  p.thermal_m3 = -3e-6;  // the float gets heavier as the hull cools
  p.thermal_tau_s = 120.0;
  p.neutral_u = 0.5;
  ControlPlant plant(p, 1.5);
  CascadeController c;
  const float target = 2.1f;
  plant.warmUpSensor();
  c.reset(firmwareInput(plant, target));
  while (plant.time() < 300.0) controlTick(plant, c, target);
  EXPECT_NEAR(c.estimator().neutral(), plant.neutralU(plant.topDepth()), 0.01);
  EXPECT_NEAR(plant.bottomDepth(), target, 0.03);
}

}  // namespace

namespace {

// The team's authority figure comes from nominal geometry: 30 % off either way, the neutral point
// still converges and the hold is still on target (no per-float retuning).
TEST(EstimatorConvergence, LearnsTheNeutralPointWithTheAuthorityThirtyPercentWrong) {
  for (const double truth_over_model : {0.7, 1.4}) {
    fs::test::PlantParams p;
    p.seed = 9;
    p.kb_scale = truth_over_model;  // the float's real authority per stroke vs the configured kb
    p.neutral_u = 0.56;
    fs::test::ControlPlant plant(p, 1.5);
    fs::control::CascadeParams params;
    params.neutral_initial = 0.45f;  // 4 mL wrong as well
    fs::control::CascadeController c(params);
    const float target = 1.5f + static_cast<float>(fs::config::FLOAT_LENGTH_M);
    plant.warmUpSensor();
    c.reset(fs::test::firmwareInput(plant, target));
    double worst_late = 0.0;
    while (plant.time() < 150.0) {
      fs::test::controlTick(plant, c, target);
      if (plant.time() > 90.0) worst_late = std::fmax(worst_late, std::fabs(plant.bottomDepth() - target));
    }
    EXPECT_NEAR(c.estimator().neutral(), plant.neutralU(plant.topDepth()), 0.01)
        << "kb x" << truth_over_model;
    EXPECT_LT(worst_late, 0.03) << "kb x" << truth_over_model;
  }
}

}  // namespace

namespace {

// The team's drag figure assumes C_d 0.9: a float with twice the drag must not read the extra drag
// at cruise speed as a wrong neutral point (it then overshoots the hold while it unlearns it). The
// drag factor takes it, and the neutral point and the holds stay right.
TEST(EstimatorConvergence, LearnsADragFactorForAFloatWithTwiceTheConfiguredDrag) {
  fs::test::PlantParams p;
  p.seed = 11;
  p.cd = 1.8;
  p.neutral_u = 0.52;
  fs::test::ControlPlant plant(p, 0.5);
  fs::control::CascadeController c;
  const float length = static_cast<float>(fs::config::FLOAT_LENGTH_M);
  plant.warmUpSensor();
  float target = 2.5f + length;  // a 2 m dive, then up to 1.5 m: drag shows at speed
  c.reset(fs::test::firmwareInput(plant, target));
  double overshoot = 0.0;
  while (plant.time() < 90.0) {
    fs::test::controlTick(plant, c, target);
    overshoot = std::fmax(overshoot, plant.bottomDepth() - target);
  }
  target = 1.5f + length;
  while (plant.time() < 180.0) {
    fs::test::controlTick(plant, c, target);
    if (plant.time() > 100.0) overshoot = std::fmax(overshoot, target - plant.bottomDepth());
  }
  EXPECT_GT(c.estimator().dragFactor(), 1.4f);
  EXPECT_LT(c.estimator().dragFactor(), 2.6f);
  EXPECT_NEAR(c.estimator().neutral(), plant.neutralU(plant.topDepth()), 0.01);
  EXPECT_NEAR(plant.bottomDepth(), target, 0.02);
  EXPECT_LT(overshoot, 0.01);  // 1.8 cm with the drag factor held at 1
}

}  // namespace
