// The shipped scenario files load, and each flies headless to a report.
#include <gtest/gtest.h>

#include <filesystem>

#include "sim/mission_run.h"
#include "sim/scenario.h"

namespace fs::sim {
namespace {

std::vector<std::string> scenarioFiles() {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(FLOAT_SIM_SCENARIOS))
    if (e.path().extension() == ".json") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ScenarioFiles, EveryShippedScenarioLoadsAndNamesItself) {
  const auto files = scenarioFiles();
  ASSERT_GE(files.size(), 5u);
  for (const std::string& f : files) {
    Scenario sc;
    ASSERT_NO_THROW(loadScenarioFile(sc, f)) << f;
    EXPECT_EQ(sc.name + ".json", std::filesystem::path(f).filename().string()) << f;
  }
}

TEST(ScenarioFiles, FaultScenarioAppliesEveryFault) {
  Scenario sc;
  loadScenarioFile(sc, std::string(FLOAT_SIM_SCENARIOS) + "/faults.json");
  sc.run.max_sim_s = 700.0;
  const MissionResult r = runMission(sc, MissionOptions{});
  ASSERT_EQ(r.faults.size(), 6u);
  for (const FaultRecord& f : r.faults) {
    EXPECT_GE(f.started_s, f.fault.at_s) << faultName(f.fault.kind);
    EXPECT_LT(f.started_s, f.fault.at_s + 0.01) << faultName(f.fault.kind);
  }
  EXPECT_EQ(r.espa_boots, 2);
}

}  // namespace
}  // namespace fs::sim
