// Corner floats of docs/physics.md §3 flown in float-sim's world with the team's configuration only:
// every hold is captured (float-sim's verdict on the hold packets, truth and reported), nothing
// touches the ice or breaks the surface, and the float does not oscillate: between GO and the end of
// its last hold the true top depth turns round (by more than 5 cm) no more than once per leg.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "population.h"
#include "sim/mission_run.h"

namespace fs::bench {
namespace {

// Turning points of the true top depth with a hysteresis of `band` metres, in [from_s, to_s].
int turningPoints(const fs::sim::MissionResult& r, double from_s, double to_s, double band) {
  int turns = 0;
  int dir = 0;  // +1 going down, -1 going up
  double extreme = 0.0;
  bool started = false;
  for (const fs::sim::TruthSample& s : r.trace) {
    if (s.t_s < from_s || s.t_s > to_s) continue;
    if (!started) {
      extreme = s.top_m;
      started = true;
      continue;
    }
    if (dir >= 0 && s.top_m > extreme) extreme = s.top_m;
    if (dir <= 0 && s.top_m < extreme) extreme = s.top_m;
    if (dir >= 0 && s.top_m < extreme - band) {
      turns += dir != 0;
      dir = -1;
      extreme = s.top_m;
    } else if (dir <= 0 && s.top_m > extreme + band) {
      turns += dir != 0;
      dir = 1;
      extreme = s.top_m;
    }
  }
  return turns;
}

void flyCorner(const char* name, const FloatTruth& t) {
  FloatCase f = makeFloat(t);
  f.scenario.name = name;
  f.scenario.sim.seed = 11;
  f.scenario.run.setup = setupFor(f, "cascade");
  const fs::sim::MissionResult r = fs::sim::runMission(f.scenario, fs::sim::MissionOptions{});
  for (const std::string& reply : r.setup_replies)
    EXPECT_EQ(reply.find("-> ERR"), std::string::npos) << reply;
  for (const fs::sim::RequirementResult& q : r.requirements)
    EXPECT_TRUE(q.pass) << name << ": " << q.name << ": " << q.detail;
  ASSERT_EQ(r.packet_holds.size(), 4u) << name;
  for (const fs::sim::PacketHold& h : r.packet_holds) {
    EXPECT_LT(h.rms_m, 0.04) << name << " profile " << h.profile << (h.deep ? " deep" : " shallow");
    EXPECT_LT(h.max_m, 0.10) << name << " profile " << h.profile << (h.deep ? " deep" : " shallow");
  }
  EXPECT_EQ(r.ice_contacts, 0) << name;
  EXPECT_EQ(r.surface_breaches, 0) << name;
  // Four legs (down, up, down, up) turn round three times; a limit cycle turns every ~20 s.
  ASSERT_GE(r.holds_done_s, 0.0) << name;
  EXPECT_LE(turningPoints(r, r.go_accepted_s, r.holds_done_s, 0.05), 4) << name;
}

// A corner's hull and stepper; everything else is float-sim's default float.
FloatTruth corner(double diameter_m, double length_m, double volume_m3, double speed_hz) {
  FloatTruth t;
  t.diameter_m = diameter_m;
  t.length_m = length_m;
  t.volume_m3 = volume_m3;
  t.speed_hz = speed_hz;
  return t;
}

constexpr double kSlowestStepHz = 940.0;  // a 25 s stroke

TEST(CornerFloats, SmallestAuthorityLargestInertiaSlowestStroke) {
  // 9 L hull, heavy added mass, 2 x 60 mL, 25 s stroke: kb ~ 0.034 m/s^2
  FloatTruth t = corner(0.15, 0.60, 9.0e-3, kSlowestStepHz);
  t.ca = 0.25;
  t.accel = 2000.0;
  t.air_m3 = 15e-6;
  t.compression = -1.0e-6;
  flyCorner("weak_heavy_slow", t);
}

TEST(CornerFloats, LargestAuthoritySmallestInertiaFastestStroke) {
  // 3 L hull, light added mass, 2 x 100 mL, 8 s stroke: kb ~ 0.2 m/s^2
  FloatTruth t = corner(0.09, 0.50, 3.0e-3, 2940.0);
  t.ca = 0.05;
  t.syringe_m3 = 67e-6;
  t.accel = 20000.0;
  t.miss = 0.01;
  flyCorner("strong_light_fast", t);
}

TEST(CornerFloats, LargestDrag) {
  // wide, short hull, Cd 1.2 and the most linear drag
  FloatTruth t = corner(0.15, 0.45, hullVolume(0.15, 0.45, 0.9), FloatTruth{}.speed_hz);
  t.cd = 1.2;
  t.linear_drag = linearDrag(t.diameter_m, 1.0);
  flyCorner("high_drag", t);
}

TEST(CornerFloats, SmallestDragSlowestStroke) {
  // slim, long hull, Cd 0.8, no linear drag: it coasts furthest
  FloatTruth t = corner(0.09, 1.0, hullVolume(0.09, 1.0, 0.95), kSlowestStepHz);
  t.cd = 0.8;
  t.linear_drag = 0.0;
  flyCorner("low_drag_slow", t);
}

TEST(CornerFloats, HighDragLongHullSlowStroke) {
  // A long hull with Cd 1.2 and the most linear drag on a 25 s stroke: to rise at cruise speed it
  // must be far lighter than neutral and its stop takes longest. Without the governor (governor_m 0)
  // the ice supervisor's full sink cut every ascent short and neither shallow hold was captured.
  FloatTruth t = corner(0.10, 1.0, hullVolume(0.10, 1.0, 0.88), kSlowestStepHz);
  t.cd = 1.2;
  t.linear_drag = linearDrag(t.diameter_m, 1.0);
  t.syringe_m3 = 47e-6;
  t.neutral_u = 0.56;
  flyCorner("high_drag_long_slow", t);
}

}  // namespace
}  // namespace fs::bench
