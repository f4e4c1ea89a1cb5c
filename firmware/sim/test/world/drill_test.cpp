// Fault drills on float-sim's control channel: what the station's Simulator panel sends reaches the
// World's faults, bad lines say what is valid, and the truth line carries the plant's state.
#include "sim/drill.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>

namespace fs::sim {
namespace {

std::string freshDir(const char* name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   (std::string("sim-drill-") + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

struct DrillWorld : ::testing::Test {
  void SetUp() override {
    WorldOptions o;
    o.data_dir = freshDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    world = std::make_unique<World>(SimParams{}, o);
    world->begin();
    world->runUntil(2.0);
  }
  nlohmann::ordered_json drill(const std::string& line) {
    nlohmann::ordered_json reply;
    EXPECT_TRUE(applyDrill(*world, line, reply)) << line;
    return reply;
  }
  std::unique_ptr<World> world;
};

TEST_F(DrillWorld, RadioDropStartsNowAndEndsAfterItsDuration) {
  const auto reply = drill("fault link_drop 5");
  EXPECT_EQ(reply["event"], "fault");
  EXPECT_EQ(reply["kind"], "link_drop");
  EXPECT_NEAR(reply["at_s"].get<double>(), 2.0, 0.01);
  EXPECT_FALSE(world->link().up());
  world->runUntil(6.0);
  EXPECT_FALSE(world->link().up());
  world->runUntil(7.5);
  EXPECT_TRUE(world->link().up());
}

TEST_F(DrillWorld, FaultWithoutDurationLastsUntilFaultEnd) {
  drill("fault pressure_stick");
  world->runUntil(30.0);
  EXPECT_EQ(world->faults().back().ended_s, -1.0);
  const auto reply = drill("fault-end pressure_stick");
  EXPECT_EQ(reply["event"], "fault_end");
  EXPECT_EQ(reply["ended"], 1);
  EXPECT_GT(world->faults().back().ended_s, 29.0);
  EXPECT_EQ(drill("fault-end pressure_stick")["ended"], 0);  // nothing active any more
}

TEST_F(DrillWorld, EspaResetRebootsTheFloat) {
  const int boots = world->espaBoots();
  const auto reply = drill("fault espa_reset");
  EXPECT_EQ(reply["ended"], true);
  EXPECT_EQ(world->espaBoots(), boots + 1);
}

TEST_F(DrillWorld, LossRateIsSetWithinZeroToOne) {
  EXPECT_EQ(drill("loss 0.4")["loss_rate"], 0.4);
  EXPECT_DOUBLE_EQ(world->link().lossRate(), 0.4);
  const auto bad = drill("loss 1.5");
  EXPECT_EQ(bad["event"], "control_error");
  EXPECT_NE(bad["error"].get<std::string>().find("[0, 1]"), std::string::npos);
  EXPECT_DOUBLE_EQ(world->link().lossRate(), 0.4);  // a bad line changes nothing
}

TEST_F(DrillWorld, BadLinesNameWhatIsValid) {
  const size_t before = world->faults().size();
  for (const char* line : {"fault", "fault flood", "fault link_drop -3", "fault link_drop nan",
                           "fault battery_sag 10 99", "fault link_drop 10 1", "fault link_drop 1 2 3 4"}) {
    const auto reply = drill(line);
    EXPECT_EQ(reply["event"], "control_error") << line;
    EXPECT_FALSE(reply["error"].get<std::string>().empty()) << line;
  }
  EXPECT_NE(drill("fault flood")["error"].get<std::string>().find("battery_sag"), std::string::npos);
  EXPECT_EQ(world->faults().size(), before);
  nlohmann::ordered_json reply;
  EXPECT_FALSE(applyDrill(*world, "speed 2", reply));  // not a drill: the caller's own command
}

TEST_F(DrillWorld, TruthCarriesThePlantAndMissionTimeFromGo) {
  auto truth = truthEvent(*world);
  EXPECT_EQ(truth["event"], "truth");
  EXPECT_EQ(truth["go"], 0);
  EXPECT_TRUE(truth["mission_t_s"].is_null());
  EXPECT_NEAR(truth["top_m"].get<double>(), world->plant().topDepthM(), 1e-5);
  world->plant().setState(1.25, 0.0);
  truth = truthEvent(*world);
  EXPECT_NEAR(truth["top_m"].get<double>(), 1.25, 1e-5);
  EXPECT_GT(truth["bottom_m"].get<double>(), 1.25);
}

TEST(DrillCatalog, ListsEveryFaultKindWithItsValueRange) {
  const auto catalog = drillCatalog();
  ASSERT_EQ(catalog.size(), static_cast<size_t>(FaultKind::ProfilePowerCut) + 1);
  for (const auto& entry : catalog) {
    FaultKind kind{};
    EXPECT_TRUE(parseFaultKind(entry["kind"].get<std::string>(), kind)) << entry.dump();
  }
  const auto sag =
      std::find_if(catalog.begin(), catalog.end(), [](const auto& e) { return e["kind"] == "battery_sag"; });
  ASSERT_NE(sag, catalog.end());
  EXPECT_EQ((*sag)["value"]["max"], 12.0);
  EXPECT_TRUE((*sag)["windowed"].get<bool>());
}

}  // namespace
}  // namespace fs::sim
