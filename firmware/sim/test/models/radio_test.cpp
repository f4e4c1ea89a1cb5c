// The virtual ESP-NOW link: blocked underwater, restored at the surface, MAC-level results, losses,
// faults and RSSI that follows emergence.
#include "sim/radio.h"

#include <gtest/gtest.h>

namespace fs::sim {
namespace {

struct LinkFixture : ::testing::Test {
  RadioParams params() {
    RadioParams p;
    p.loss_rate = 0.0;
    p.rssi_noise_db = 0.0;
    return p;
  }
  double t = 0.0;
  void run(VirtualLink& link, double seconds) {
    for (double end = t + seconds; t < end; t += 1e-3) link.advance(t);
  }
};

TEST_F(LinkFixture, DeliversWhileTheAntennaIsOutOfTheWater) {
  VirtualLink link(params(), Rng(1, 1));
  link.setAntennaClearance(0.10);
  const uint8_t frame[36] = {1, 2, 3};
  ASSERT_TRUE(link.endpoint(VirtualLink::Espb).send(frame, sizeof frame));
  EXPECT_EQ(link.endpoint(VirtualLink::Espb).sendResult(), hal::SendResult::Pending);
  run(link, 0.05);
  EXPECT_EQ(link.endpoint(VirtualLink::Espb).sendResult(), hal::SendResult::Delivered);
  uint8_t buf[250];
  EXPECT_EQ(link.endpoint(VirtualLink::Espa).receive(buf, sizeof buf), sizeof frame);
  EXPECT_EQ(buf[2], 3);
  EXPECT_LT(link.endpoint(VirtualLink::Espa).lastRssi(), 0);
}

TEST_F(LinkFixture, BlockedUnderwaterAndRestoredAtTheSurface) {
  VirtualLink link(params(), Rng(1, 1));
  uint8_t buf[250];
  const uint8_t frame[248] = {7};
  link.setAntennaClearance(-0.5);  // float at depth
  ASSERT_TRUE(link.endpoint(VirtualLink::Espa).send(frame, sizeof frame));
  run(link, 0.1);
  EXPECT_EQ(link.endpoint(VirtualLink::Espa).sendResult(), hal::SendResult::Failed);
  EXPECT_EQ(link.endpoint(VirtualLink::Espb).receive(buf, sizeof buf), 0u);
  EXPECT_GT(link.stats().attempts_blocked_underwater, 0u);
  link.setAntennaClearance(0.08);  // back at the surface
  ASSERT_TRUE(link.endpoint(VirtualLink::Espa).send(frame, sizeof frame));
  run(link, 0.1);
  EXPECT_EQ(link.endpoint(VirtualLink::Espa).sendResult(), hal::SendResult::Delivered);
  EXPECT_EQ(link.endpoint(VirtualLink::Espb).receive(buf, sizeof buf), sizeof frame);
}

TEST_F(LinkFixture, FaultDropsTheLinkWhileActive) {
  VirtualLink link(params(), Rng(1, 1));
  link.setAntennaClearance(0.1);
  link.setFaultDown(true);
  const uint8_t frame[8] = {};
  link.endpoint(VirtualLink::Espb).send(frame, sizeof frame);
  run(link, 0.1);
  EXPECT_EQ(link.endpoint(VirtualLink::Espb).sendResult(), hal::SendResult::Failed);
  EXPECT_GT(link.stats().attempts_lost_fault, 0u);
  link.setFaultDown(false);
  link.endpoint(VirtualLink::Espb).send(frame, sizeof frame);
  run(link, 0.1);
  EXPECT_EQ(link.endpoint(VirtualLink::Espb).sendResult(), hal::SendResult::Delivered);
}

TEST_F(LinkFixture, LostAcksLeaveThePeerWithAFrameTheSenderThinksFailed) {
  RadioParams p = params();
  p.loss_rate = 0.6;
  p.mac_retries = 1;
  VirtualLink link(p, Rng(5, 1));
  link.setAntennaClearance(0.1);
  const uint8_t frame[8] = {};
  uint8_t buf[250];
  int asymmetric = 0;
  for (int i = 0; i < 400; ++i) {
    link.endpoint(VirtualLink::Espa).send(frame, sizeof frame);
    run(link, 0.02);
    const bool got = link.endpoint(VirtualLink::Espb).receive(buf, sizeof buf) > 0;
    if (got && link.endpoint(VirtualLink::Espa).sendResult() == hal::SendResult::Failed) ++asymmetric;
  }
  EXPECT_GT(asymmetric, 20);
  EXPECT_GT(link.stats().attempts_lost_random, 100u);
  EXPECT_EQ(link.stats().delivered[0] - link.stats().acked[0], static_cast<uint64_t>(asymmetric));
}

TEST_F(LinkFixture, RssiFollowsEmergence) {
  VirtualLink link(params(), Rng(1, 1));
  link.setAntennaClearance(0.12);
  const int8_t clear = link.rssiNow();
  link.setAntennaClearance(0.03);
  const int8_t low = link.rssiNow();
  EXPECT_EQ(clear, -48);
  EXPECT_LT(low, clear - 20);
}

TEST_F(LinkFixture, BurstOutagesHappenAtTheConfiguredRate) {
  RadioParams p = params();
  p.burst_per_min = 6.0;
  p.burst_mean_s = 1.0;
  VirtualLink link(p, Rng(2, 1));
  link.setAntennaClearance(0.1);
  int down_ms = 0;
  for (int i = 0; i < 600000; ++i) {
    link.advance(i * 1e-3);
    down_ms += link.up() ? 0 : 1;
  }
  EXPECT_NEAR(static_cast<double>(link.stats().bursts), 60.0, 20.0);  // 10 minutes at 6/min
  EXPECT_NEAR(down_ms / 1000.0, 60.0, 25.0);                          // ~1 s each
}

TEST_F(LinkFixture, RefusesOversizeFramesAndSwitchedOffRadios) {
  VirtualLink link(params(), Rng(1, 1));
  uint8_t big[251] = {};
  EXPECT_FALSE(link.endpoint(VirtualLink::Espa).send(big, sizeof big));
  link.setEndpointOff(VirtualLink::Espa, true);
  EXPECT_FALSE(link.endpoint(VirtualLink::Espa).send(big, 10));
  EXPECT_EQ(link.stats().refused[0], 2u);
}

}  // namespace
}  // namespace fs::sim
