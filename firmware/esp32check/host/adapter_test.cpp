// Host tests of the ESP32 adapters' own logic, run against the stand-in headers with a test double
// of the WiFi task (fake_wifi.h). Built once per Arduino core generation, so both ESP-NOW callback
// signatures are exercised. The libraries themselves are not under test.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "board/espnow_radio.h"
#include "board/vl53l7cx_frame.h"
#include "config.h"
#include "fake_wifi.h"

namespace {

using fs::hal::SendResult;

constexpr uint8_t kPeer[6] = {0x88, 0x57, 0x21, 0x84, 0x8C, 0xE8};
constexpr uint8_t kStranger[6] = {0x88, 0x57, 0x21, 0x84, 0x8C, 0xE9};

class EspNowRadioTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fake::reset();
    ASSERT_TRUE(radio.begin());
  }
  fs::board::EspNowRadio radio{kPeer};
};

std::vector<uint8_t> espNowActionFrame(const uint8_t (&sender)[6]) {
  std::vector<uint8_t> f(24 + 4 + 8 + 4, 0);  // header, category + OUI, body, FCS
  f[0] = 0xD0;                                // management / action
  std::memcpy(&f[10], sender, 6);             // addr2
  f[24] = 127;                                // vendor-specific action
  f[25] = 0x18;
  f[26] = 0xFE;
  f[27] = 0x34;
  return f;
}

TEST_F(EspNowRadioTest, BeginJoinsChannelOneWithTheConfiguredPeerOnly) {
  const fake::WifiState& w = fake::wifi();
  EXPECT_EQ(w.mode, WIFI_MODE_STA);
  EXPECT_GE(w.disconnects, 1) << "a stored AP could pull the STA to another channel";
  EXPECT_EQ(w.channel, fs::config::ESPNOW_CHANNEL);
  ASSERT_EQ(w.peers.size(), 1u);
  EXPECT_EQ(std::memcmp(w.peers[0].mac, kPeer, 6), 0);
  EXPECT_EQ(w.peers[0].channel, fs::config::ESPNOW_CHANNEL);
  EXPECT_EQ(w.peers[0].ifidx, WIFI_IF_STA);
  EXPECT_FALSE(w.peers[0].encrypt);
  EXPECT_NE(w.recv_cb, nullptr);
  EXPECT_NE(w.send_cb, nullptr);
#if ESP_IDF_VERSION < ESP_IDF_VERSION_VAL(5, 0, 0)
  EXPECT_TRUE(w.promiscuous) << "IDF 4.4: RSSI comes from the sniffer";
  EXPECT_EQ(w.promiscuous_filter, static_cast<uint32_t>(WIFI_PROMIS_FILTER_MASK_MGMT));
#else
  EXPECT_FALSE(w.promiscuous) << "IDF 5: RSSI comes with the frame";
#endif
}

TEST_F(EspNowRadioTest, FramesFromThePeerAreQueuedInOrderAndOthersDropped) {
  const uint8_t a[3] = {1, 2, 3};
  const uint8_t b[2] = {9, 8};
  fake::receive(kPeer, a, 3, -50);
  fake::receive(kStranger, b, 2, -40);
  fake::receive(kPeer, b, 2, -51);
  EXPECT_EQ(fake::wifi().last_queue_send_wait, 0u) << "the WiFi task must never block";
  uint8_t buf[250];
  ASSERT_EQ(radio.receive(buf, sizeof buf), 3u);
  EXPECT_EQ(std::memcmp(buf, a, 3), 0);
  ASSERT_EQ(radio.receive(buf, sizeof buf), 2u);
  EXPECT_EQ(std::memcmp(buf, b, 2), 0);
  EXPECT_EQ(radio.receive(buf, sizeof buf), 0u);
}

TEST_F(EspNowRadioTest, OversizedAndEmptyFramesAreDropped) {
  std::vector<uint8_t> big(251, 7);
  fake::receive(kPeer, big.data(), 251, -50);
  fake::receive(kPeer, big.data(), 0, -50);
  uint8_t buf[260];
  EXPECT_EQ(radio.receive(buf, sizeof buf), 0u);
  fake::receive(kPeer, big.data(), 250, -50);
  EXPECT_EQ(radio.receive(buf, sizeof buf), 250u);
}

TEST_F(EspNowRadioTest, AFullQueueDropsAndCountsInsteadOfBlocking) {
  const uint8_t x = 42;
  for (int i = 0; i < 20; ++i) fake::receive(kPeer, &x, 1, -50);
  EXPECT_EQ(radio.droppedFrames(), 12u) << "queue depth is 8";
  uint8_t buf[8];
  int got = 0;
  while (radio.receive(buf, sizeof buf) > 0) ++got;
  EXPECT_EQ(got, 8);
}

TEST_F(EspNowRadioTest, SendIsPendingUntilTheCallbackReportsDelivery) {
  EXPECT_EQ(radio.sendResult(), SendResult::Idle);
  const uint8_t frame[4] = {1, 0, 0, 0};
  ASSERT_TRUE(radio.send(frame, 4));
  EXPECT_EQ(radio.sendResult(), SendResult::Pending);
  fake::sendDone(kPeer, true);
  EXPECT_EQ(radio.sendResult(), SendResult::Delivered);
  ASSERT_TRUE(radio.send(frame, 4));
  EXPECT_EQ(radio.sendResult(), SendResult::Pending) << "a new frame never inherits the old result";
  fake::sendDone(kPeer, false);
  EXPECT_EQ(radio.sendResult(), SendResult::Failed);
}

TEST_F(EspNowRadioTest, ACallbackThatRunsBeforeSendReturnsIsNotLost) {
  fake::wifi().complete_inside_send = true;
  fake::wifi().inside_send_delivered = true;
  const uint8_t frame[2] = {5, 6};
  ASSERT_TRUE(radio.send(frame, 2));
  EXPECT_EQ(radio.sendResult(), SendResult::Delivered);
}

TEST_F(EspNowRadioTest, RefusedSendsReturnFalseAndLeaveTheResultAlone) {
  const uint8_t frame[2] = {5, 6};
  fake::wifi().next_send_error = ESP_ERR_ESPNOW_NO_MEM;
  EXPECT_FALSE(radio.send(frame, 2));
  EXPECT_EQ(radio.sendResult(), SendResult::Idle);
  std::vector<uint8_t> big(251, 0);
  EXPECT_FALSE(radio.send(big.data(), big.size()));
  EXPECT_TRUE(fake::wifi().sent.empty());
}

TEST_F(EspNowRadioTest, SendResultsForAnotherDestinationAreIgnored) {
  const uint8_t frame[1] = {1};
  ASSERT_TRUE(radio.send(frame, 1));
  fake::sendDone(kStranger, true);
  EXPECT_EQ(radio.sendResult(), SendResult::Pending);
}

TEST_F(EspNowRadioTest, RssiIsThePeersOnly) {
  EXPECT_EQ(radio.lastRssi(), 0);
#if ESP_IDF_VERSION >= ESP_IDF_VERSION_VAL(5, 0, 0)
  const uint8_t x = 1;
  fake::receive(kPeer, &x, 1, -63);
  EXPECT_EQ(radio.lastRssi(), -63);
  fake::receive(kStranger, &x, 1, -30);
  EXPECT_EQ(radio.lastRssi(), -63);
#else
  fake::sniff(espNowActionFrame(kPeer), -63, WIFI_PKT_MGMT);
  EXPECT_EQ(radio.lastRssi(), -63);
  fake::sniff(espNowActionFrame(kStranger), -30, WIFI_PKT_MGMT);
  EXPECT_EQ(radio.lastRssi(), -63) << "a neighbour's ESP-NOW frame is not our link";
  std::vector<uint8_t> beacon = espNowActionFrame(kPeer);
  beacon[0] = 0x80;  // beacon from the peer's MAC
  fake::sniff(beacon, -20, WIFI_PKT_MGMT);
  EXPECT_EQ(radio.lastRssi(), -63);
#endif
}

TEST_F(EspNowRadioTest, SuspendFailsThePendingFrameAndResumeRestoresTheLink) {
  const uint8_t frame[1] = {1};
  ASSERT_TRUE(radio.send(frame, 1));
  radio.suspend();
  EXPECT_FALSE(fake::wifi().espnow_initialised);
  EXPECT_EQ(radio.sendResult(), SendResult::Failed) << "no callback will come for it";
  EXPECT_FALSE(radio.send(frame, 1));
  fake::wifi().mode = WIFI_MODE_AP;  // the OTA window
  ASSERT_TRUE(radio.resume());
  EXPECT_EQ(fake::wifi().mode, WIFI_MODE_STA);
  EXPECT_EQ(fake::wifi().channel, fs::config::ESPNOW_CHANNEL);
  ASSERT_EQ(fake::wifi().peers.size(), 1u);
  ASSERT_TRUE(radio.send(frame, 1));
  fake::sendDone(kPeer, true);
  EXPECT_EQ(radio.sendResult(), SendResult::Delivered);
}

TEST(EspNowActionSender, RecognisesOnlyEspressifActionFrames) {
  std::vector<uint8_t> f = espNowActionFrame(kPeer);
  const uint8_t* sender = fs::board::espNowActionSender(f.data(), f.size());
  ASSERT_NE(sender, nullptr);
  EXPECT_EQ(std::memcmp(sender, kPeer, 6), 0);
  EXPECT_EQ(fs::board::espNowActionSender(f.data(), 27), nullptr) << "truncated";
  f[26] = 0x00;  // another vendor's OUI
  EXPECT_EQ(fs::board::espNowActionSender(f.data(), f.size()), nullptr);
}

// ---- VL53L7CX frame reduction ----------------------------------------------------------------------

VL53L7CX_ResultsData frameWithAllZones(int16_t mm, uint8_t status) {
  VL53L7CX_ResultsData f{};
  for (unsigned z = 0; z < 16; ++z) {
    f.nb_target_detected[z] = 1;
    f.distance_mm[z * VL53L7CX_NB_TARGET_PER_ZONE] = mm;
    f.target_status[z * VL53L7CX_NB_TARGET_PER_ZONE] = status;
  }
  return f;
}

uint16_t reduce(const VL53L7CX_ResultsData& f, bool* ok = nullptr) {
  uint16_t mm = 0xFFFF;
  const bool valid =
      fs::board::centralMinimumMm(f, fs::config::TOF_ZONE_MASK, fs::config::TOF_RAW_OFFSET_MM, mm);
  if (ok != nullptr) *ok = valid;
  return valid ? mm : 0xFFFF;
}

TEST(Vl53l7cxFrame, MinimumOfTheCentralZonesMinusTheRawOffset) {
  VL53L7CX_ResultsData f = frameWithAllZones(80, 5);
  f.distance_mm[0] = 20;   // corner zone: outside the 0x0660 mask
  f.distance_mm[15] = 20;  // corner zone
  f.distance_mm[9] = 70;   // central
  f.distance_mm[6] = 75;   // central
  EXPECT_EQ(reduce(f), 70 - fs::config::TOF_RAW_OFFSET_MM);
}

TEST(Vl53l7cxFrame, AcceptsStatus5And9AndNothingElse) {
  for (uint8_t status : {0, 1, 2, 3, 4, 6, 7, 8, 10, 11, 12, 13, 255}) {
    bool ok = true;
    reduce(frameWithAllZones(60, status), &ok);
    EXPECT_FALSE(ok) << "status " << int(status);
  }
  VL53L7CX_ResultsData f = frameWithAllZones(60, 3);
  f.target_status[10] = 9;  // merged target in one central zone
  f.distance_mm[10] = 66;
  EXPECT_EQ(reduce(f), 60u);
}

TEST(Vl53l7cxFrame, ZonesWithoutTargetsOrNonPositiveDistancesDoNotCount) {
  VL53L7CX_ResultsData f = frameWithAllZones(90, 5);
  f.nb_target_detected[5] = 0;
  f.distance_mm[5] = 10;
  f.distance_mm[6] = 0;
  f.distance_mm[9] = -4;
  EXPECT_EQ(reduce(f), 90u - fs::config::TOF_RAW_OFFSET_MM);
}

TEST(Vl53l7cxFrame, OffsetIsFlooredAtZero) {
  EXPECT_EQ(reduce(frameWithAllZones(4, 5)), 0u);
}

}  // namespace
