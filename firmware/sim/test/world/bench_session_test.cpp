// A headless bench session (run.go = false): the virtual station sends each setup line, waits for a
// bench job it starts to end (its "# done", or its duration when the radio lost that line under
// water), and never sends GO.
#include <gtest/gtest.h>

#include <algorithm>

#include "sim/mission_run.h"
#include "sim/scenario.h"

namespace fs::sim {
namespace {

double firstLineAt(const MissionResult& r, const std::string& text) {
  for (const StationLine& l : r.lines)
    if (l.text == text) return l.t_s;
  return -1.0;
}

TEST(BenchSession, WaitsForEachBenchJobAndSendsNoGo) {
  Scenario sc;
  sc.sim.pool.release_at_s = 1.0;  // free in the hole: the job's log comes back by radio
  sc.run.go = false;
  sc.run.go_at_s = 25.0;  // after boot homing
  sc.run.setup = {"SYRINGE_SET 0.1 6", "CASCADE_GET"};
  const MissionResult r = runMission(sc, MissionOptions{});
  ASSERT_EQ(r.setup_replies.size(), 2u);
  EXPECT_EQ(r.setup_replies[0], "SYRINGE_SET 0.1 6 -> SYRINGE_SET_RECVD");
  EXPECT_EQ(r.setup_replies[1], "CASCADE_GET -> CASCADE_GET_RECVD");
  const double acked = firstLineAt(r, "SYRINGE_SET_RECVD");
  const double done = firstLineAt(r, "# done");
  const double next = firstLineAt(r, "CASCADE_GET_RECVD");
  ASSERT_GT(acked, 0.0);
  EXPECT_NEAR(done - acked, 6.0, 0.3);  // the job ran its 6 s
  EXPECT_GT(next, done);                // and the next line waited for it
  EXPECT_LT(r.go_accepted_s, 0.0);      // no GO
  EXPECT_TRUE(r.gave_up.empty()) << r.gave_up;
}

TEST(BenchSession, AJobWhoseDoneWasLostEndsOnItsDuration) {
  Scenario sc;
  sc.sim.pool.release_at_s = 1.0;
  sc.run.go = false;
  sc.run.go_at_s = 25.0;  // after boot homing
  sc.run.max_sim_s = 200.0;
  sc.run.setup = {"SYRINGE_SET 0.95 20", "PROFILE_GET"};  // sinks: "# done" is sent from under water
  const MissionResult r = runMission(sc, MissionOptions{});
  ASSERT_EQ(r.setup_replies.size(), 2u) << (r.setup_replies.empty() ? "" : r.setup_replies[0]);
  EXPECT_EQ(firstLineAt(r, "# done"), -1.0);
  // The next line went out after the job's 20 s (and, the float being under water, was not delivered).
  EXPECT_EQ(r.setup_replies[1].rfind("PROFILE_GET -> ERR not_delivered PROFILE_GET", 0), 0u)
      << r.setup_replies[1];
  double err_at = -1.0;
  for (const StationLine& l : r.lines)
    if (l.text.rfind("ERR not_delivered PROFILE_GET", 0) == 0) err_at = l.t_s;
  EXPECT_GT(err_at - firstLineAt(r, "SYRINGE_SET_RECVD"), 20.0);
  EXPECT_TRUE(r.gave_up.empty()) << r.gave_up;
}

}  // namespace
}  // namespace fs::sim
