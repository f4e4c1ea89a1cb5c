// The cascade controller runs in fixed memory: not one heap allocation after construction, through
// phases, fail-safe, supervisor overrides and parameter changes. Counted by alloc/alloc_count.cpp,
// core_tests' one replacement of the global operator new.
#include <gtest/gtest.h>

#include "alloc/alloc_count.h"
#include "control/cascade_controller.h"
#include "support/control_plant.h"

namespace {

TEST(CascadeMemory, NoAllocationAfterConstruction) {
  fs::test::PlantParams p;
  p.neutral_u = 0.5;
  fs::test::ControlPlant plant(p, 0.0);
  fs::control::CascadeController c;
  char err[96];

  // Only the controller's own calls count (the simulated pool may allocate, the firmware may not).
  long controller_allocations = 0;
  auto counted = [&](auto&& call) {
    const long before = heapAllocations();
    call();
    controller_allocations += heapAllocations() - before;
  };
  plant.warmUpSensor();
  counted([&] { c.reset(fs::test::firmwareInput(plant, 2.5f)); });
  for (int k = 0; k < 2400; ++k) {  // 120 s
    const float target = k < 800 ? 2.5f : 1.0f;
    plant.setSensorFailed(k >= 2000 && k < 2100);  // fail-safe path
    const fs::control::ControlInput in = fs::test::firmwareInput(plant, target);
    counted([&] {
      if (k == 800) c.reset(in);
      if (k == 1200) c.setParam("v_max_mps", 0.4f, err, sizeof err);  // provoke the supervisor
      if (k == 1200) c.setParam("no_such_param", 1.0f, err, sizeof err);
    });
    float u = 0.0f;
    counted([&] { u = c.update(in); });
    plant.stepper().moveTo(fs::config::uToMotorPos(u));
    for (int i = 0; i < 50; ++i) plant.step(0.001);
  }
  EXPECT_EQ(controller_allocations, 0);
  EXPECT_GT(c.failsafeEntries(), 0u);
}

TEST(CascadeMemory, TheCounterSeesAllocations) {
  const long before = heapAllocations();
  int* leak_check = new int(3);
  EXPECT_EQ(heapAllocations() - before, 1);
  delete leak_check;
}

}  // namespace
