// float-sim parity for HIL (issue 17): on a dry bench (WorldOptions::dry_bench) float-sim's float
// never leaves the deck, and ESPA, switched to HIL on its own console, flies the whole mission in its
// on-board copy of the plant, through the real bridge and virtual radio.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "float_common.h"
#include "sim/world.h"

namespace fs::sim {
namespace {

std::string freshDir(const char* name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   (std::string("sim-test-") + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// Runs until ESPB prints a line starting with `prefix` (collected in `seen`) or `seconds` pass.
bool runUntilLine(World& w, const std::string& prefix, double seconds, std::string& seen) {
  const double end = w.nowS() + seconds;
  std::string buf;
  while (w.nowS() < end) {
    w.step();
    buf += w.stationPort().takeOutput();
    for (size_t nl; (nl = buf.find('\n')) != std::string::npos;) {
      std::string l = buf.substr(0, nl);
      buf.erase(0, nl + 1);
      if (!l.empty() && l.back() == '\r') l.pop_back();
      seen += l + "\n";
      if (l.rfind(prefix, 0) == 0) return true;
    }
  }
  return false;
}

TEST(HilWorld, DryBenchMissionFliesInEspasOwnPlant) {
  SimParams p;
  WorldOptions o;
  o.data_dir = freshDir("hil");
  o.dry_bench = true;
  std::string espa;
  o.espa_console_sink = [&espa](const std::string& bytes) { espa += bytes; };
  World w(p, o);
  w.begin();
  w.runUntil(20.0);  // boot: zeroing and homing
  const std::string on = "SIM_ON\r\n";
  w.espaConsole().feed(on.data(), on.size());
  w.runUntil(21.0);
  ASSERT_NE(espa.find("# HIL on: depth is SIMULATED"), std::string::npos) << espa;
  std::string seen;
  const std::string go = "GO\n";
  w.stationPort().feed(go.data(), go.size());
  ASSERT_TRUE(runUntilLine(w, "GO_RECVD", 5.0, seen)) << seen;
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
  seen.clear();
  const std::string status = "STATUS\n";
  w.stationPort().feed(status.data(), status.size());
  ASSERT_TRUE(runUntilLine(w, "CONNECTED", 2.0, seen)) << seen;
  EXPECT_NE(seen.find(" | HIL\n"), std::string::npos) << seen;
  std::filesystem::remove_all(o.data_dir);
}

}  // namespace
}  // namespace fs::sim
