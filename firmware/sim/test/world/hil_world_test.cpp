// float-sim parity for HIL (issue 17): on a dry bench (WorldOptions::dry_bench) float-sim's float
// never leaves the deck, and ESPA, switched to HIL on its own console, flies the whole mission in its
// on-board copy of the plant, through the real bridge and virtual radio.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "float_common.h"
#include "sim/world.h"
#include "world_rig.h"

namespace fs::sim {
namespace {

TEST(HilWorld, DryBenchMissionFliesInEspasOwnPlant) {
  WorldOptions o;
  o.dry_bench = true;
  std::string espa;
  o.espa_console_sink = [&espa](const std::string& bytes) { espa += bytes; };
  test::WorldRig rig("hil", SimParams{}, o);
  World& w = rig.world();
  w.runUntil(20.0);  // boot: zeroing and homing
  const std::string on = "SIM_ON\r\n";
  w.espaConsole().feed(on.data(), on.size());
  w.runUntil(21.0);
  ASSERT_NE(espa.find("# HIL on: depth is SIMULATED"), std::string::npos) << espa;
  ASSERT_EQ(rig.ask("GO", "GO_RECVD", 5.0), "GO_RECVD") << rig.seen();
  double deepest_truth = -1.0;
  const double end = w.nowS() + 600.0;
  bool done = false;
  std::string buf;
  while (!done && w.nowS() < end) {
    w.step();
    deepest_truth = std::max(deepest_truth, w.plant().topDepthM());
    buf += w.stationPort().takeOutput();
    done = buf.find(std::string(kFloatIdleWithData) + "\r\n") != std::string::npos;
  }
  ASSERT_TRUE(done) << "the HIL mission never finished: "
                    << buf.substr(buf.size() > 2000 ? buf.size() - 2000 : 0);
  EXPECT_LT(deepest_truth, 0.0) << "float-sim's own float stayed on the bench";
  EXPECT_TRUE(w.plant().held());
  EXPECT_NE(buf.find("hold_deep:held"), std::string::npos) << "the simulated float held the deep band";
  EXPECT_NE(buf.find("mission complete: P1 deep=held shallow=held P2 deep=held shallow=held"),
            std::string::npos)
      << buf.substr(buf.size() > 3000 ? buf.size() - 3000 : 0);
  const std::string status = rig.ask("STATUS", "CONNECTED", 2.0);
  ASSERT_NE(status, "") << rig.seen();
  EXPECT_NE(status.find(" | HIL"), std::string::npos) << status;
}

}  // namespace
}  // namespace fs::sim
