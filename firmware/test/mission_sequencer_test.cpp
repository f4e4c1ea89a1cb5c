// The MATE mission sequencer on scripted depth traces: hold counted right, 7 judge packets per hold
// at 0, 5, ..., 30 s all in band, restarts after an excursion, each timeout outcome, surface wait.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "mission/sequencer.h"

namespace fs::mission {
namespace {

struct Logged {
  RowKind kind;
  int profile;
  float t;
  std::string phase;
  float depth;
  float top;
  float bottom;
  int hold_index;
};

class Collect : public RowSink {
 public:
  std::vector<Logged> rows;
  void row(const Row& r) override {
    rows.push_back(
        {r.kind, r.profile, r.time_s, r.phase, r.depth_m, r.sample.top_m, r.sample.bottom_m, r.hold_index});
  }
  std::vector<Logged> judges(const std::string& phase, int profile) const {
    std::vector<Logged> out;
    for (const Logged& l : rows) {
      if (l.kind == RowKind::Judge && l.phase == phase && l.profile == profile) out.push_back(l);
    }
    return out;
  }
  bool hasEvent(const std::string& prefix) const {
    for (const Logged& l : rows) {
      if (l.kind == RowKind::Event && l.phase.rfind(prefix, 0) == 0) return true;
    }
    return false;
  }
};

constexpr float kLength = 0.60f;

// Runs the sequencer at 50 ms ticks. `trace(t_s, cmd)` returns the bottom depth for this tick
// given the last command (NaN = invalid sample).
struct Flight {
  Sequencer seq;
  Collect sink;
  Plan plan;
  uint32_t now = 1000;
  Command cmd;

  void go(const std::function<float(float, const Command&)>& trace, float max_s) {
    seq.start(plan, now);
    const uint32_t start = now;
    while (!seq.finished() && (now - start) < static_cast<uint32_t>(max_s * 1000)) {
      const float t = static_cast<float>(now - start) / 1000.0f;
      const float bottom = trace(t, cmd);
      Sample s;
      s.valid = !std::isnan(bottom);
      s.bottom_m = s.valid ? bottom : 0;
      s.top_m = s.bottom_m - kLength;
      s.sensor_m = s.bottom_m - 0.58f;
      s.pressure_kpa = 101.3f + 9.78f * s.sensor_m;
      cmd = seq.tick(now, s, sink);
      now += 50;
    }
  }
};

// A float that moves toward the commanded target at `speed` m/s.
std::function<float(float, const Command&)> follower(float speed) {
  auto depth = std::make_shared<float>(0.6f);
  auto last = std::make_shared<float>(0.0f);
  return [=](float t, const Command& cmd) {
    const float dt = t - *last;
    *last = t;
    if (cmd.control) {
      const float err = cmd.target_bottom_m - *depth;
      const float step = speed * dt;
      *depth += std::fabs(err) <= step ? err : (err > 0 ? step : -step);
    }
    return *depth;
  };
}

void expectHold(const std::vector<Logged>& rows, float target, bool bottom_ref, float tol) {
  ASSERT_EQ(rows.size(), 7u);
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].hold_index, static_cast<int>(i));
    const float d = bottom_ref ? rows[i].bottom : rows[i].top;
    EXPECT_LE(std::fabs(d - target), tol) << "packet " << i << " at t=" << rows[i].t;
    EXPECT_FLOAT_EQ(rows[i].depth, d) << "judge depth uses the rule's reference";
    if (i > 0) {
      EXPECT_NEAR(rows[i].t - rows[i - 1].t, 5.0f, 0.051f);
    }
  }
  EXPECT_NEAR(rows.back().t - rows.front().t, 30.0f, 0.051f);
}

TEST(Sequencer, TwoProfilesWithSevenInBandPacketsPerHold) {
  Flight r;
  r.go(follower(0.15f), 2000);
  ASSERT_TRUE(r.seq.finished());
  EXPECT_EQ(r.seq.phase(), Phase::Done);
  for (int k = 1; k <= 2; ++k) {
    expectHold(r.sink.judges("hold_deep", k), 2.5f, true, 0.33f);
    expectHold(r.sink.judges("hold_shallow", k), 0.40f, false, 0.33f);
    EXPECT_EQ(r.seq.deepOutcome(k), HoldOutcome::Held);
    EXPECT_EQ(r.seq.shallowOutcome(k), HoldOutcome::Held);
  }
  EXPECT_GE(r.seq.judgeRows(), 20);
  EXPECT_TRUE(r.sink.hasEvent("hold_deep:held"));
  EXPECT_TRUE(r.sink.hasEvent("hold_shallow:held"));
  EXPECT_TRUE(r.sink.hasEvent("surface_wait:done"));
  // Samples at 1 Hz all the way, judge rows in the descent every 5 s from its start.
  int samples = 0;
  for (const Logged& l : r.sink.rows) samples += l.kind == RowKind::Sample ? 1 : 0;
  const float total = r.sink.rows.back().t;
  EXPECT_NEAR(samples, total, 2.0);
  const auto descent = r.sink.judges("descending", 1);
  ASSERT_GE(descent.size(), 2u);
  EXPECT_FLOAT_EQ(descent[0].t, 0.0f);
  EXPECT_NEAR(descent[1].t, 5.0f, 0.051f);
}

TEST(Sequencer, TheHoldStartsOnCaptureNotOnCrossingTheBandEdge) {
  Flight r;
  // Descend at 0.1 m/s from 0.6 m: the band edge (2.19 m with its margin) is crossed at t = 15.9 s,
  // the 6 cm capture (2.44 m) at t = 18.4 s, which is where the hold's t = 0 packet is.
  r.go([](float t, const Command&) { return std::min(0.6f + 0.1f * t, 2.5f); }, 60);
  const auto hold = r.sink.judges("hold_deep", 1);
  ASSERT_EQ(hold.size(), 7u);
  EXPECT_NEAR(hold[0].t, 18.4f, 0.06f);
  EXPECT_LE(std::fabs(hold[0].bottom - 2.5f), 0.061f);
  EXPECT_EQ(r.seq.phase(), Phase::Ascent);
}

TEST(Sequencer, AFloatThatSettlesInsideTheBandButShortOfCaptureNeverStartsItsHold) {
  Flight r;
  // Parked 0.2 m short of the target: inside the MATE band, but not settled on the target.
  r.go([](float t, const Command&) { return std::min(0.6f + 0.1f * t, 2.3f); }, 60);
  EXPECT_TRUE(r.sink.judges("hold_deep", 1).empty());
  EXPECT_EQ(r.seq.phase(), Phase::Descent);
}

TEST(Sequencer, AnExcursionRestartsTheHoldAndItsPacketSequence) {
  Flight r;
  // In band from t = 10 s; out of band (2.9 m) during 22..24 s; back in band afterwards.
  r.go(
      [](float t, const Command&) {
        if (t < 10) return 1.0f;
        if (t >= 22 && t < 24) return 2.9f;
        return 2.5f;
      },
      120);
  EXPECT_TRUE(r.sink.hasEvent("hold_deep:left_band:held=12.0s"));
  const auto hold = r.sink.judges("hold_deep", 1);
  // 3 packets of the interrupted hold (0, 5, 10 s) then a full sequence of 7 from t = 24 s.
  ASSERT_EQ(hold.size(), 10u);
  std::vector<Logged> last7(hold.end() - 7, hold.end());
  expectHold(last7, 2.5f, true, 0.33f);
  EXPECT_NEAR(last7[0].t, 24.0f, 0.06f);
  EXPECT_EQ(r.seq.deepOutcome(1), HoldOutcome::Held);
}

TEST(Sequencer, DescentTimeoutNeverInBand) {
  Flight r;
  // Bottom at 1.7 m: outside the deep band, and its top (1.1 m) outside the shallow band too.
  r.go([](float, const Command&) { return 1.7f; }, 200);
  EXPECT_TRUE(r.sink.hasEvent("descent_timeout:never_in_band"));
  EXPECT_EQ(r.seq.deepOutcome(1), HoldOutcome::NeverInBand);
  EXPECT_EQ(r.seq.phase(), Phase::Ascent) << "a timeout is not a failure: the ascent follows";
  for (const Logged& l : r.sink.rows) {
    if (l.phase == "descent_timeout:never_in_band") {
      EXPECT_NEAR(l.t, 180.0f, 0.06f);
    }
  }
  EXPECT_TRUE(r.sink.judges("hold_deep", 1).empty());
}

TEST(Sequencer, DescentTimeoutWithAnIncompleteHold) {
  Flight r;
  r.go([](float t, const Command&) { return t < 165 ? 1.2f : 2.5f; }, 200);
  EXPECT_EQ(r.seq.deepOutcome(1), HoldOutcome::HoldIncomplete);
  EXPECT_TRUE(r.sink.hasEvent("descent_timeout:hold_incomplete:best=15.0s"));
  EXPECT_EQ(r.sink.judges("hold_deep", 1).size(), 4u);  // 0, 5, 10, 15 s
  EXPECT_EQ(r.seq.phase(), Phase::Ascent);
}

TEST(Sequencer, AscentTimeoutThenTheNextProfile) {
  Flight r;
  // Holds the deep band for ever: the ascent never reaches the shallow band.
  r.go([](float, const Command&) { return 2.5f; }, 170);
  EXPECT_EQ(r.seq.deepOutcome(1), HoldOutcome::Held);
  EXPECT_EQ(r.seq.shallowOutcome(1), HoldOutcome::NeverInBand);
  EXPECT_TRUE(r.sink.hasEvent("ascent_timeout:never_in_band"));
  EXPECT_EQ(r.seq.profile(), 2);
  EXPECT_EQ(r.seq.phase(), Phase::DeepHold);
}

TEST(Sequencer, TargetsUseTheRightReferences) {
  Flight r;
  Command seen_deep, seen_shallow, seen_surface;
  auto f = follower(0.15f);
  r.go(
      [&](float t, const Command& c) {
        if (r.seq.phase() == Phase::Descent) seen_deep = c;
        if (r.seq.phase() == Phase::Ascent) seen_shallow = c;
        if (r.seq.phase() == Phase::SurfaceWait) seen_surface = c;
        return f(t, c);
      },
      2000);
  EXPECT_FLOAT_EQ(seen_deep.target_bottom_m, 2.5f);
  EXPECT_FLOAT_EQ(seen_shallow.target_bottom_m, 0.40f + kLength);
  EXPECT_FLOAT_EQ(seen_surface.target_bottom_m, 0.10f + kLength);
  EXPECT_TRUE(seen_surface.control);
  // Rows of the surface wait belong to no profile.
  for (const Logged& l : r.sink.rows) {
    if (l.phase == "surface_wait") {
      EXPECT_EQ(l.profile, 0);
    }
  }
}

TEST(Sequencer, InvalidSamplesBetweenPacketsNeitherCountNorReset) {
  Flight r;
  // In band from t = 5 s with invalid samples between the packet slots (t = 5, 10, ... s).
  r.go(
      [](float t, const Command&) {
        if (t < 5) return 1.0f;
        if (std::fmod(t - 5.0f, 5.0f) > 1.0f && std::fmod(t - 5.0f, 5.0f) < 4.0f) return NAN;
        return 2.5f;
      },
      80);
  EXPECT_EQ(r.seq.deepOutcome(1), HoldOutcome::Held);
  expectHold(r.sink.judges("hold_deep", 1), 2.5f, true, 0.33f);
  EXPECT_FALSE(r.sink.hasEvent("hold_deep:left_band"));
  EXPECT_FALSE(r.sink.hasEvent("hold_deep:restarted"));
}

TEST(Sequencer, APacketDueWhileTheDepthIsInvalidRestartsTheHoldSoPacketsStayFiveSecondsApart) {
  Flight r;
  // Captured at t = 5 s; the depth is invalid from 14.5 to 16 s, over the packet due at 15 s.
  r.go(
      [](float t, const Command&) {
        if (t < 5) return 1.0f;
        if (t >= 14.5f && t < 16.0f) return NAN;
        return 2.5f;
      },
      90);
  EXPECT_EQ(r.seq.deepOutcome(1), HoldOutcome::Held);
  EXPECT_TRUE(r.sink.hasEvent("hold_deep:restarted:depth_gap"));
  std::vector<Logged> hold = r.sink.judges("hold_deep", 1);
  ASSERT_GE(hold.size(), 7u);
  hold.erase(hold.begin(), hold.end() - 7);  // the 7 of the restarted hold
  expectHold(hold, 2.5f, true, 0.33f);
  EXPECT_GE(hold.front().t, 16.0f);
}

TEST(Sequencer, PoolPlanHoldsEightSecondsWithFivePackets) {
  Flight r;
  r.plan.count = 1;
  r.plan.deep_bottom_m = 0.63f + 0.5f;
  r.plan.shallow_top_m = 0.06f;
  r.plan.tolerance_m = 0.1f;
  r.plan.hold_s = 8.0f;
  r.plan.judge_period_ms = 2000;
  r.plan.descent_timeout_s = 45;
  r.plan.ascent_timeout_s = 45;
  EXPECT_EQ((Sequencer{}.packetsPerHold()), 7) << "default plan";
  r.go(follower(0.1f), 500);
  EXPECT_EQ(r.seq.packetsPerHold(), 5);
  const auto hold = r.sink.judges("hold_deep", 1);
  ASSERT_EQ(hold.size(), 5u);
  EXPECT_NEAR(hold.back().t - hold.front().t, 8.0f, 0.051f);
  EXPECT_EQ(r.seq.phase(), Phase::Done);
}

TEST(Sequencer, AbortMarksThePendingHoldsAndEmitsAnEvent) {
  Flight r;
  r.go([](float, const Command&) { return 1.5f; }, 20);
  r.seq.abort(r.now, r.sink, "stop");
  EXPECT_TRUE(r.seq.finished());
  EXPECT_EQ(r.seq.phase(), Phase::Aborted);
  EXPECT_EQ(r.seq.deepOutcome(1), HoldOutcome::Aborted);
  EXPECT_TRUE(r.sink.hasEvent("aborted:stop"));
  const Command c = r.seq.tick(r.now + 50, Sample{}, r.sink);
  EXPECT_FALSE(c.control);
}

}  // namespace
}  // namespace fs::mission
