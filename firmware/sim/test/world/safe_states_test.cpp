// The safe states of issue 8 on the full simulated float (real FloatApp and BridgeApp, the physical
// plant, the ice sheet): an ESPA reset at random moments under water resumes the mission without
// touching the ice; Bar02, TOF and battery faults are answered as mission_job.h documents; a float
// parked on the bottom and brought up by the ROV still delivers its whole log.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "sim/mission_run.h"
#include "sim/scenario.h"

namespace fs::sim {
namespace {

constexpr double kGoAtS = 25.0;  // after the boot homing

Scenario mission(uint64_t seed) {
  Scenario sc;
  sc.sim.seed = seed;
  sc.run.go_at_s = kGoAtS;
  sc.run.max_sim_s = 900.0;
  sc.run.settle_s = 1.0;
  return sc;
}

int contacts(const MissionResult& r, ContactSurface surface) {
  int n = 0;
  for (const ContactEvent& c : r.contacts) n += c.surface == surface ? 1 : 0;
  return n;
}

double fastestFloorImpact(const MissionResult& r) {
  double v = 0;
  for (const ContactEvent& c : r.contacts)
    if (c.surface == ContactSurface::Floor && c.impact_speed_m_s > v) v = c.impact_speed_m_s;
  return v;
}

int downloadedKind(const MissionResult& r, const std::string& phase_prefix) {
  int n = 0;
  for (const ReportedRecord& rec : r.reported) n += rec.phase.rfind(phase_prefix, 0) == 0 ? 1 : 0;
  return n;
}

// Every row of the float's flash log reached the station: none lost, none twice.
void expectWholeLogDownloaded(const MissionResult& r) {
  EXPECT_TRUE(r.packets.stop_data) << "the download did not complete";
  EXPECT_EQ(r.packets.duplicates, 0);
  EXPECT_GT(r.packets.downloaded, 0);
  EXPECT_EQ(r.packets.downloaded, r.packets.flash_replayable);
}

TEST(SafeStates, AnEspaResetAtRandomMomentsUnderWaterResumesTheMissionAndNeverTouchesTheIce) {
  std::mt19937 pick(2026);  // fixed: the same moments every run
  std::uniform_real_distribution<double> during(kGoAtS + 15.0, kGoAtS + 235.0);
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    Scenario sc = mission(seed);
    const double at = during(pick);
    // Every other reset cuts the power mid-write: the last row loses a few bytes (a torn row).
    const int tear = seed % 2 == 0 ? static_cast<int>(3 + seed) : 0;
    sc.sim.faults.push_back(parseFaultSpec("espa_reset@" + std::to_string(at) + "::" + std::to_string(tear)));
    const MissionResult r = runMission(sc, MissionOptions{});
    SCOPED_TRACE("seed " + std::to_string(seed) + ", reset at " + std::to_string(at) + " s, torn " +
                 std::to_string(tear));
    EXPECT_EQ(r.espa_boots, 2);
    EXPECT_EQ(contacts(r, ContactSurface::Ice), 0);
    EXPECT_EQ(downloadedKind(r, "resumed_after_reset"), 1);
    EXPECT_TRUE(r.pass) << "MATE verdict after the resumed mission";
    // The flash log is intact except for the torn row: it is sealed, never replayed, and every
    // other record reaches the station once.
    EXPECT_EQ(r.packets.torn_rows, tear > 0 ? 1 : 0);
    expectWholeLogDownloaded(r);
  }
}

TEST(SafeStates, ABar02StuckOnTheWayUpSinksInsteadOfRisingBlindAndTheMissionGoesOn) {
  Scenario sc = mission(3);
  // Mid-way through the first ascent (the deep hold ends about 65 s into the mission).
  sc.sim.faults.push_back(parseFaultSpec("pressure_stick@" + std::to_string(kGoAtS + 85.0) + ":10"));
  const MissionResult r = runMission(sc, MissionOptions{});
  EXPECT_EQ(contacts(r, ContactSurface::Ice), 0);
  EXPECT_EQ(downloadedKind(r, "fault:bar02_stuck:slow_sink"), 1);
  EXPECT_EQ(downloadedKind(r, "fault_cleared:bar02"), 1);
  EXPECT_TRUE(r.pass);
  expectWholeLogDownloaded(r);
}

// A fault that ends the mission in a safe park; the team's ROV retrieves the float 300 s after GO.
MissionResult parkedAndRetrieved(uint64_t seed, const std::string& fault) {
  Scenario sc = mission(seed);
  sc.sim.faults.push_back(parseFaultSpec(fault));
  sc.sim.faults.push_back(parseFaultSpec("retrieve@" + std::to_string(kGoAtS + 300.0)));
  const MissionResult r = runMission(sc, MissionOptions{});
  EXPECT_EQ(contacts(r, ContactSurface::Ice), 0);
  EXPECT_GT(contacts(r, ContactSurface::Floor), 0) << "parked on the bottom";
  expectWholeLogDownloaded(r);
  return r;
}

TEST(SafeStates, ABar02LostForLongParksOnTheBottomAndTheRetrievedFloatDeliversItsLog) {
  const MissionResult r = parkedAndRetrieved(4, "pressure_invalid@" + std::to_string(kGoAtS + 40.0) + ":120");
  EXPECT_LT(fastestFloorImpact(r), 0.15) << "a slow sink, not a drop";
  EXPECT_EQ(downloadedKind(r, "safe_park:bar02_invalid"), 1);
  EXPECT_FALSE(r.pass);
}

TEST(SafeStates, ALowBatteryParksOnTheBottomAndTheRetrievedFloatDeliversItsLog) {
  const MissionResult r = parkedAndRetrieved(5, "battery_sag@" + std::to_string(kGoAtS + 30.0) + ":500:1.0");
  EXPECT_EQ(downloadedKind(r, "safe_park:low_battery"), 1);
}

TEST(SafeStates, ATofDropoutIsLoggedAndTheMissionStillPasses) {
  Scenario sc = mission(6);
  sc.sim.faults.push_back(parseFaultSpec("tof_dropout@" + std::to_string(kGoAtS + 20.0) + ":30"));
  const MissionResult r = runMission(sc, MissionOptions{});
  EXPECT_EQ(downloadedKind(r, "fault:tof_lost:guard_blind"), 1);
  EXPECT_EQ(downloadedKind(r, "fault_cleared:tof"), 1);
  EXPECT_EQ(contacts(r, ContactSurface::Ice), 0);
  EXPECT_TRUE(r.pass);
  expectWholeLogDownloaded(r);
}

}  // namespace
}  // namespace fs::sim
