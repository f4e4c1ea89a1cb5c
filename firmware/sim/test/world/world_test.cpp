// The World with the real FloatApp and BridgeApp: the link follows the antenna, faults are
// observable, and a seed reproduces a run exactly.
#include "sim/world.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "sim/mission_run.h"
#include "sim/scenario.h"
#include "world_rig.h"

namespace fs::sim {
namespace {

using test::WorldRig;

TEST(World, LinkIsBlockedUnderwaterAndRestoredAtTheSurface) {
  SimParams p;
  p.radio.loss_rate = 0.0;
  WorldRig rig("link", p);
  World& w = rig.world();
  w.runUntil(3.0);
  const std::string surface = rig.askStatus(1.0);
  EXPECT_NE(surface.find("CONN_OK"), std::string::npos) << surface;
  EXPECT_TRUE(w.link().up());

  w.plant().setState(1.5, 0.0);  // push the float under: the antenna is 1.38 m below the waterline
  const uint64_t blocked_before = w.link().stats().attempts_blocked_underwater;
  const std::string under = rig.askStatus(1.0);
  EXPECT_NE(under.find("CONN_LOST"), std::string::npos) << under;
  EXPECT_GT(w.link().stats().attempts_blocked_underwater, blocked_before);
  EXPECT_FALSE(w.link().up());

  w.plant().setState(-0.002, 0.0);  // back at the surface
  const std::string back = rig.askStatus(1.0);
  EXPECT_NE(back.find("CONN_OK"), std::string::npos) << back;
}

TEST(World, RssiReportedByTheBridgeFollowsTheAntenna) {
  SimParams p;
  p.radio.loss_rate = 0.0;
  p.radio.rssi_noise_db = 0.0;
  WorldRig rig("rssi", p);
  rig.world().runUntil(3.0);
  const std::string high = rig.askStatus(1.0);
  EXPECT_NE(high.find("RSSI: -48"), std::string::npos) << high;  // antenna fully clear
}

TEST(World, ClosedSerialPortLosesTrafficUntilItReopens) {
  SimParams p;
  p.faults.push_back(parseFaultSpec("serial_close@5:3"));
  WorldRig rig("serial", p);
  World& w = rig.world();
  w.runUntil(5.5);
  EXPECT_TRUE(w.stationPort().closed());
  EXPECT_EQ(rig.askStatus(1.0), "");  // nothing reaches ESPB, nothing comes back
  EXPECT_GT(w.faults().front().count, 0u);
  w.runUntil(8.5);
  EXPECT_FALSE(w.stationPort().closed());
  EXPECT_NE(rig.askStatus(1.0).find(" | BATTERY: "), std::string::npos);
}

TEST(World, IceSheetCoversThePoolOnlyOnceTheMissionHasBegun) {
  SimParams p;
  p.pool.held_until_mission = false;  // free in the deployment hole from boot
  WorldRig rig("ice", p);
  World& w = rig.world();
  w.runUntil(20.0);              // boot homing done: syringes empty, the float is buoyant
  w.plant().setState(1.0, 0.0);  // dunked in the deployment hole before GO: no sheet above it
  w.runUntil(40.0);
  EXPECT_TRUE(w.plant().contacts().empty());
  EXPECT_FALSE(w.judge().started());
  w.startMission();
  w.plant().setState(1.0, 0.0);
  w.runUntil(60.0);
  ASSERT_FALSE(w.plant().contacts().empty());
  EXPECT_EQ(w.plant().contacts().front().surface, ContactSurface::Ice);
  EXPECT_GT(w.plant().contacts().front().start_s, 40.0);
  EXPECT_TRUE(w.judge().started());
}

TEST(World, HeldAtTheWaterlineUntilGoThenReleased) {
  SimParams p;
  WorldRig rig("held", p);
  World& w = rig.world();
  w.runUntil(20.0);  // boot homing ran the syringe to 70 % (heavy) and back: a held float does not move
  EXPECT_DOUBLE_EQ(w.plant().topDepthM(), p.pool.initial_top_depth_m);
  EXPECT_TRUE(w.plant().held());
  w.startMission();
  EXPECT_FALSE(w.plant().held());
}

TEST(World, GoRecvdOnTheBridgeStartsTheMission) {
  WorldRig rig("go");
  World& w = rig.world();
  w.runUntil(22.0);
  EXPECT_LT(w.missionStartS(), 0.0);
  EXPECT_EQ(rig.ask("GO", "GO_RECVD", 3.0), "GO_RECVD");
  EXPECT_GE(w.missionStartS(), 22.0);
}

Scenario shortMission(uint64_t seed) {
  Scenario sc;
  sc.sim.seed = seed;
  sc.run.go_at_s = 25.0;  // after boot homing
  sc.run.max_sim_s = 200.0;
  sc.run.settle_s = 1.0;
  return sc;
}

TEST(MissionRun, SameSeedGivesAnIdenticalReport) {
  MissionOptions mo;
  const std::string a = reportJson(runMission(shortMission(11), mo), false);
  const std::string b = reportJson(runMission(shortMission(11), mo), false);
  const std::string c = reportJson(runMission(shortMission(12), mo), false);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(MissionRun, SameSeedGivesAnIdenticalGroundTruthCsv) {
  const std::string a = "/tmp/sim-det-a-" + std::to_string(getpid()) + ".csv";
  const std::string b = "/tmp/sim-det-b-" + std::to_string(getpid()) + ".csv";
  std::string err;
  Scenario sc = shortMission(21);
  sc.sim.hydro.current_sigma_m_s = 0.01;  // random currents and sensor noise: still identical
  ASSERT_TRUE(writeTruthCsv(runMission(sc, MissionOptions{}), a, err)) << err;
  ASSERT_TRUE(writeTruthCsv(runMission(sc, MissionOptions{}), b, err)) << err;
  auto slurp = [](const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string ta = slurp(a);
  EXPECT_GT(ta.size(), 10000u);
  EXPECT_EQ(ta, slurp(b));
  std::remove(a.c_str());
  std::remove(b.c_str());
}

TEST(MissionRun, ReportCarriesTheRequiredFields) {
  MissionOptions mo;
  const MissionResult r = runMission(shortMission(3), mo);
  const std::string j = reportJson(r);
  for (const char* key : {"\"mission_time_s\"", "\"verdict\"", "\"pass\"", "\"requirements\"", "\"holds\"",
                          "\"ice_contacts\"", "\"floor_contacts\"", "\"packets\"", "\"speed_factor\""})
    EXPECT_NE(j.find(key), std::string::npos) << key;
  EXPECT_GE(r.go_accepted_s, 25.0);  // the virtual station got GO_RECVD
  EXPECT_TRUE(r.packets.pre_descent);
  EXPECT_FALSE(r.trace.empty());
}

const FaultRecord& faultOf(const MissionResult& r, FaultKind kind) {
  for (const FaultRecord& f : r.faults)
    if (f.fault.kind == kind) return f;
  static FaultRecord none;
  ADD_FAILURE() << "fault " << faultName(kind) << " missing from the result";
  return none;
}

TEST(MissionRun, EveryScheduledFaultIsObservable) {
  Scenario sc = shortMission(5);
  sc.run.go_at_s = 1e9;  // no mission: the float sits at the surface, where the link is used
  sc.run.max_sim_s = 60.0;
  auto add = [&](const char* spec) { sc.sim.faults.push_back(parseFaultSpec(spec)); };
  add("lose_steps@2::300");  // during boot homing, while the motor runs
  add("pressure_stick@22:5");
  add("link_drop@30:5");
  add("serial_close@37:6");  // spans a STATUS poll (every 5 s)
  add("battery_sag@42:5:2.0");
  add("espa_reset@50");
  MissionOptions mo;
  const MissionResult r = runMission(sc, mo);
  EXPECT_EQ(faultOf(r, FaultKind::LoseSteps).count, 300u);
  EXPECT_GT(faultOf(r, FaultKind::PressureStick).count, 0u);
  EXPECT_GT(faultOf(r, FaultKind::LinkDrop).count, 0u);
  EXPECT_GT(faultOf(r, FaultKind::SerialClose).count, 0u);
  const FaultRecord& sag = faultOf(r, FaultKind::BatterySag);
  EXPECT_LT(sag.value, 1000.0 * (sc.sim.battery.full_v - 2.0) + 50.0);
  EXPECT_EQ(faultOf(r, FaultKind::EspaReset).count, 2u);
  EXPECT_EQ(r.espa_boots, 2);
  for (const FaultRecord& f : r.faults) EXPECT_GE(f.started_s, f.fault.at_s) << faultName(f.fault.kind);
  const std::string j = reportJson(r);
  for (const char* key : {"\"steps_lost\":300", "\"frozen_reads\"", "\"attempts_lost\"", "\"bytes_dropped\"",
                          "\"min_read_mv\"", "\"espa_boots\":2"})
    EXPECT_NE(j.find(key), std::string::npos) << key;
}

}  // namespace
}  // namespace fs::sim
