// HIL runs in fixed memory on ESPA: not one heap allocation after the pool is constructed, through
// SIM_CONFIG (both forms, and rejected lines), SIM_ON/SIM_OFF and hours of plant steps with ice and
// floor contacts. Counted by alloc/alloc_count.cpp, core_tests' one replacement of operator new.
#include <gtest/gtest.h>

#include "alloc/alloc_count.h"
#include "config.h"
#include "hil_pool.h"

namespace {

TEST(HilMemory, NoAllocationAfterConstruction) {
  static fs::espa::HilPool pool;  // static: constructed before counting, as at ESPA's boot
  const long before = heapAllocations();
  char err[600];
  fs::espa::HilConfig cfg;
  ASSERT_TRUE(
      pool.parseConfig("neutral_u=0.45 pool_depth_m=3 ice=1 radio_off_under_water=1", cfg, err, sizeof err))
      << err;
  pool.configure(cfg);
  EXPECT_FALSE(pool.parseConfig("bogus=1", cfg, err, sizeof err));
  ASSERT_TRUE(pool.parseConfig("0.35 0.05 1.5 3.0", cfg, err, sizeof err)) << err;
  pool.configure(cfg);
  uint32_t now = 1000;
  for (int session = 0; session < 3; ++session) {
    pool.start(now, 1013.0f);
    pool.release();
    // Heavy to the floor, light up under the ice, back down: contacts open and close.
    const int32_t positions[] = {fs::config::uToMotorPos(0.95f), fs::config::uToMotorPos(0.0f),
                                 fs::config::uToMotorPos(0.8f)};
    for (int32_t pos : positions) {
      for (int tick = 0; tick < 60000; ++tick) {
        now += 5;
        pool.advance(now, pos);
        if (tick % 10 == 0) (void)pool.samplePressureMbar();
      }
    }
    pool.stop();
  }
  EXPECT_GT(pool.plant().contacts().size(), 0u) << "the run touched the floor or the ice";
  EXPECT_EQ(heapAllocations() - before, 0) << "allocations after construction";
}

}  // namespace
