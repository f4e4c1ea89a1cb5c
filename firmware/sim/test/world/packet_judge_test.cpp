// float-sim's verdict on a hold: the float's 7 judge packets, 5 s apart, in band on the depth it
// reported AND on the true depth of the same reference point, at the packets and between them.
#include "sim/packet_judge.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "sim/mission_run.h"
#include "sim/scenario.h"

namespace fs::sim {
namespace {

constexpr double kL = config::FLOAT_LENGTH_M;

// A deep hold from t = 100 s: 7 packets every `spacing` s reporting `reported(t)` (bottom), the true
// bottom following `truth(t)` at 10 Hz.
struct Hold {
  std::vector<ReportedRecord> records;
  std::vector<TruthSample> trace;
};

Hold deepHold(const std::function<double(double)>& truth, const std::function<double(double)>& reported,
              double spacing = 5.0) {
  Hold h;
  for (double t = 80.0; t <= 150.0; t += 0.1) {
    TruthSample s{};
    s.t_s = t;
    s.bottom_m = truth(t);
    s.top_m = s.bottom_m - kL;
    h.trace.push_back(s);
  }
  for (int i = 0; i < 7; ++i) {
    const double t = 100.0 + i * spacing;
    h.records.push_back({t, 1, t - 10.0, reported(t), "bottom", kDeepHoldPhase, "judge", truth(t)});
  }
  return h;
}

TEST(PacketJudge, PassesAHoldInBandOnReportedAndTrueDepthWithItsErrors) {
  const Hold h = deepHold([](double t) { return 2.52 + 0.01 * std::sin(t); }, [](double) { return 2.51; });
  const PacketHold r = judgeHoldPackets(h.records, h.trace, 1, true, JudgeRules{});
  EXPECT_TRUE(r.pass) << r.failed;
  EXPECT_EQ(r.packets, 7);
  EXPECT_NEAR(r.last_s - r.first_s, 30.0, 1e-9);
  EXPECT_NEAR(r.mean_m, 0.02, 0.003);
  EXPECT_LT(r.max_m, 0.031);
  EXPECT_NEAR(r.rms_m, std::sqrt(0.02 * 0.02 + 0.5 * 0.01 * 0.01), 0.002);
  EXPECT_NEAR(r.bias_m, 2.51 - 2.52, 0.01);
}

TEST(PacketJudge, FailsWhenTheTrueDepthLeavesTheBandDuringThePacketsWhileTheReportedDepthStaysIn) {
  // The reported depth sits on the target; the true bottom drifts up through 2.17 m after 115 s.
  const Hold h = deepHold([](double t) { return t < 115.0 ? 2.5 : 2.5 - 0.05 * (t - 115.0); },
                          [](double) { return 2.5; });
  const PacketHold r = judgeHoldPackets(h.records, h.trace, 1, true, JudgeRules{});
  EXPECT_FALSE(r.pass);
  EXPECT_EQ(r.failed, "true_out_of_band_at_packet");
}

TEST(PacketJudge, FailsWhenTheTrueDepthLeavesTheBandOnlyBetweenPackets) {
  // Out of band for 2 s between the 3rd and the 4th packet; every packet instant is in band.
  const Hold h =
      deepHold([](double t) { return (t > 111.5 && t < 113.5) ? 2.9 : 2.5; }, [](double) { return 2.5; });
  const PacketHold r = judgeHoldPackets(h.records, h.trace, 1, true, JudgeRules{});
  EXPECT_FALSE(r.pass);
  EXPECT_EQ(r.failed, "true_out_of_band_between_packets");
}

TEST(PacketJudge, FailsPacketsThatAreNotFiveSecondsApartOrReportedOutOfBand) {
  const auto on_target = [](double) { return 2.5; };
  EXPECT_EQ(judgeHoldPackets(deepHold(on_target, on_target, 4.0).records,
                             deepHold(on_target, on_target, 4.0).trace, 1, true, JudgeRules{})
                .failed,
            "spacing");
  const Hold out = deepHold(on_target, [](double t) { return t > 110.0 ? 2.85 : 2.5; });
  EXPECT_EQ(judgeHoldPackets(out.records, out.trace, 1, true, JudgeRules{}).failed, "reported_out_of_band");
  Hold six = deepHold(on_target, on_target);
  six.records.pop_back();
  EXPECT_EQ(judgeHoldPackets(six.records, six.trace, 1, true, JudgeRules{}).failed, "no_packets");
  // The shallow hold of the same profile is judged on its own packets: none here.
  EXPECT_FALSE(judgeHoldPackets(six.records, six.trace, 1, false, JudgeRules{}).pass);
}

TEST(PacketJudge, AFloatThatMisjudgesItsPortDepthFailsOnTruthWhileItsRecordsLookRight) {
  // The team entered a port 0.45 m deeper than it is: every reported depth is 0.45 m too deep, so
  // the float holds its reported bottom at 2.5 m with the true bottom near 2.05 m, out of the band.
  Scenario sc;
  sc.run.setup = {"CASCADE_SET port_zero_m 0.47"};
  const MissionResult r = runMission(sc, MissionOptions{});
  EXPECT_FALSE(r.pass);
  bool deep_checked = false;
  for (const RequirementResult& q : r.requirements) {
    if (q.name == "profile1_records_show_deep_hold") {
      EXPECT_TRUE(q.pass) << q.detail;
    }
    if (q.name == "profile1_deep_hold") {
      deep_checked = true;
      EXPECT_FALSE(q.pass);
      EXPECT_NE(q.detail.find("true depth outside the band"), std::string::npos) << q.detail;
    }
  }
  EXPECT_TRUE(deep_checked);
  ASSERT_FALSE(r.packet_holds.empty());
  EXPECT_NEAR(r.packet_holds.front().bias_m, 0.45, 0.03);
}

TEST(PacketJudge, TheDensityTheTeamEnteredScalesItsDepth) {
  // Sea-water density (the Bar02 library's default) entered for a fresh-water pool: every depth
  // reads 3 % shallow, so the float holds its reported bottom at 2.5 m with the true bottom ~6 cm
  // deeper (about 1.9 m of port depth x 32/997). Still in the band, and the bias is reported.
  Scenario sc;
  sc.run.setup = {"CASCADE_SET water_kg_m3 1029"};
  const MissionResult r = runMission(sc, MissionOptions{});
  ASSERT_FALSE(r.packet_holds.empty());
  EXPECT_NEAR(r.packet_holds.front().bias_m, -0.061, 0.012);
  EXPECT_TRUE(r.pass);
}

TEST(PacketJudge, TheDefaultFloatPassesWithNoDepthBiasAndTheIceStaysUntilItsLastHoldPacket) {
  const MissionResult r = runMission(Scenario{}, MissionOptions{});
  ASSERT_TRUE(r.pass);
  EXPECT_LT(std::fabs(r.depth_bias_m), 0.005);  // the port's depth at zeroing is accounted for
  ASSERT_EQ(r.packet_holds.size(), 4u);
  EXPECT_GE(r.holds_done_s, r.packet_holds.back().last_s - 1e-9);
  EXPECT_EQ(r.ice_contacts, 0);
  EXPECT_EQ(r.surface_breaches, 0);
}

}  // namespace
}  // namespace fs::sim
