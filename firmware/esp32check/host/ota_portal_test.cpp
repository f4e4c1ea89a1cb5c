// TRY_UPLOAD's service window on the host: credentials, ESP-NOW hand-over, routes and the upload
// flow, against test doubles of the web server, Update and WiFi. The core3 test binary is built with
// throwaway AP credentials, the core2 one without (the refusal path).
#include "board/ota_portal.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "board/espnow_radio.h"
#include "config.h"
#include "fake_web.h"
#include "fake_wifi.h"

namespace {

constexpr uint8_t kPeer[6] = {0x88, 0x57, 0x21, 0x84, 0x8C, 0xE8};
constexpr const char* kLog = "/mission/current_profile.csv";

class CapturedConsole : public fs::hal::Console {
 public:
  size_t read(char*, size_t) override { return 0; }
  void write(const char* data, size_t len) override { text.append(data, len); }
  std::string text;
};

class OtaPortalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fake::reset();
    fake::resetWeb();
    ASSERT_TRUE(radio.begin());
  }
  fs::board::EspNowRadio radio{kPeer};
  CapturedConsole console;
  fs::board::OtaPortal portal{radio, console};
};

#ifdef FLOAT_AP_SSID

TEST_F(OtaPortalTest, OpenHandsTheRadioToTheAccessPoint) {
  ASSERT_TRUE(portal.open(kLog));
  EXPECT_TRUE(portal.isOpen());
  EXPECT_FALSE(fake::wifi().espnow_initialised);
  EXPECT_EQ(fake::wifi().mode, WIFI_MODE_AP);
  EXPECT_TRUE(fake::web().soft_ap_up);
  EXPECT_EQ(fake::web().soft_ap_ssid, FLOAT_AP_SSID);
  EXPECT_EQ(fake::web().soft_ap_channel, fs::config::ESPNOW_CHANNEL);
  EXPECT_TRUE(fake::web().server_running);
  EXPECT_NE(console.text.find("http://192.168.4.1/"), std::string::npos) << console.text;
}

TEST_F(OtaPortalTest, CloseRestoresEspNow) {
  ASSERT_TRUE(portal.open(kLog));
  portal.close();
  EXPECT_FALSE(portal.isOpen());
  EXPECT_FALSE(fake::web().server_running);
  EXPECT_FALSE(fake::web().soft_ap_up);
  EXPECT_TRUE(fake::wifi().espnow_initialised);
  EXPECT_EQ(fake::wifi().mode, WIFI_MODE_STA);
  ASSERT_EQ(fake::wifi().peers.size(), 1u);
  EXPECT_TRUE(radio.up());
  EXPECT_NE(console.text.find("ESP-NOW restored"), std::string::npos);
}

TEST_F(OtaPortalTest, AnAccessPointFailureLeavesEspNowRunning) {
  fake::web().soft_ap_ok = false;
  EXPECT_FALSE(portal.open(kLog));
  EXPECT_FALSE(portal.isOpen());
  EXPECT_TRUE(radio.up());
  EXPECT_TRUE(fake::wifi().espnow_initialised);
  EXPECT_FALSE(fake::web().server_running);
}

TEST_F(OtaPortalTest, ServesStatusAndTheMissionLog) {
  ASSERT_TRUE(portal.open(kLog));
  portal.setStatusJson("{\"state\":\"OTA\"}");
  fake::Response status = fake::get("/status.json");
  EXPECT_EQ(status.code, 200);
  EXPECT_EQ(status.type, "application/json");
  EXPECT_EQ(status.body, "{\"state\":\"OTA\"}");
  portal.setStatusJson(std::string(600, 'x').c_str());
  EXPECT_EQ(fake::get("/status.json").body.size(), 511u) << "bounded copy, never an overrun";

  fake::Response missing = fake::get("/log.csv");
  EXPECT_EQ(missing.code, 404);
  EXPECT_NE(missing.body.find("no mission log"), std::string::npos);
  fake::web().existing_files.push_back(kLog);
  fake::Response log = fake::get("/log.csv");
  EXPECT_EQ(log.code, 200);
  EXPECT_EQ(log.file, kLog);
  EXPECT_EQ(log.type, "text/csv");

  EXPECT_EQ(fake::get("/update.php").code, 404);
  EXPECT_EQ(fake::get("/").code, 200);
}

TEST_F(OtaPortalTest, AGoodUploadRebootsFromPollAfterTheResponse) {
  ASSERT_TRUE(portal.open(kLog));
  const std::vector<uint8_t> image(10000, 0xE9);
  fake::Response r = fake::upload("/update", image, 1436);
  EXPECT_EQ(r.code, 200);
  EXPECT_TRUE(fake::web().update_ended);
  EXPECT_EQ(fake::web().update_written, image.size());
  EXPECT_EQ(fake::web().restarts, 0) << "never restart inside the web callback";
  fake::web().now_ms = 5000;
  portal.poll();
  EXPECT_EQ(fake::web().restarts, 0) << "the response needs a moment to leave";
  fake::web().now_ms = 6000;
  portal.poll();
  EXPECT_EQ(fake::web().restarts, 1);
}

TEST_F(OtaPortalTest, AFailedWriteAbortsAndKeepsTheRunningImage) {
  ASSERT_TRUE(portal.open(kLog));
  fake::web().update_short_write_at = 4000;
  fake::Response r = fake::upload("/update", std::vector<uint8_t>(10000, 1), 1000);
  EXPECT_EQ(r.code, 500);
  EXPECT_TRUE(fake::web().update_aborted);
  EXPECT_FALSE(fake::web().update_ended);
  fake::web().now_ms = 100000;
  portal.poll();
  EXPECT_EQ(fake::web().restarts, 0);
}

TEST_F(OtaPortalTest, ClosingMidUploadAbortsTheUpdate) {
  ASSERT_TRUE(portal.open(kLog));
  fake::Route& route = fake::web().routes.at("/update");
  AsyncWebServerRequest req;
  std::vector<uint8_t> chunk(512, 0);
  route.on_upload(&req, String("fw.bin"), 0, chunk.data(), chunk.size(), false);
  ASSERT_TRUE(fake::web().update_running);
  portal.close();
  EXPECT_TRUE(fake::web().update_aborted);
  EXPECT_TRUE(radio.up());
}

#else

TEST_F(OtaPortalTest, RefusesToOpenWithoutBuildCredentials) {
  EXPECT_FALSE(portal.open(kLog));
  EXPECT_FALSE(portal.isOpen());
  EXPECT_TRUE(radio.up()) << "ESP-NOW is not touched";
  EXPECT_TRUE(fake::wifi().espnow_initialised);
  EXPECT_FALSE(fake::web().soft_ap_up);
  EXPECT_NE(console.text.find("FLOAT_AP_SSID"), std::string::npos) << console.text;
}

#endif

}  // namespace
