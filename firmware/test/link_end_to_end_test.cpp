// ESPB's BridgeApp and ESPA's FloatApp joined by fake radios: the exact USB lines the station sees
// for STATUS, GO, a rejected parameter, completion and LISTENING.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "bridge/bridge_app.h"
#include "float_profile.h"
#include "support/float_rig.h"
#include "support/pool_plant.h"

namespace fs {
namespace {

// ESPA's heartbeat carries the hash of the profile it flies (here the defaults); STATUS ends with it.
// What the float's heartbeat adds to STATUS: its profile's hash and its current (the fake INA219's).
// Then the contract: ESPB's own, and ESPA's from its heartbeat (the same build, so the same hash).
std::string cfg() {
  char hex[80];
  std::snprintf(hex, sizeof hex, " | CFG %08lx | CURRENT: 65%s%s/%s",
                static_cast<unsigned long>(espa::profileHash(espa::defaultProfileImage())),
                status::kContractSuffix, kContractHash, kContractHash);
  return hex;
}

class LinkTest : public ::testing::Test {
 protected:
  test::FloatRig rig;
  test::FakeRadio espb_radio;
  test::FakeConsole usb;
  test::FakeStatusLed led;
  espb::BridgeApp bridge{espb::BridgeHardware{espb_radio, usb, led}};
  std::vector<std::string> lines;

  void SetUp() override {
    rig.radio.peer = &espb_radio;
    espb_radio.peer = &rig.radio;
    bridge.begin(0);
    rig.before_tick = [this](test::FloatRig& r) {
      bridge.tick(r.now);
      for (auto& l : usb.takeLines()) lines.push_back(l);
    };
    rig.boot();
    rig.run(50);  // the bridge prints the first heartbeat's FLOAT_IDLE
  }
  void send(const std::string& line, uint32_t ms = 200) {
    usb.input += line + "\r\n";
    rig.run(ms);
  }
  int count(const std::string& line) const {
    int n = 0;
    for (const auto& l : lines) n += l == line ? 1 : 0;
    return n;
  }
  int countPrefix(const std::string& p) const {
    int n = 0;
    for (const auto& l : lines) n += l.rfind(p, 0) == 0 ? 1 : 0;
    return n;
  }
  bool waitFor(const std::string& line, uint32_t max_ms) {
    return rig.runUntil([&] { return count(line) > 0; }, max_ms);
  }
};

TEST_F(LinkTest, TheStationSeesTheDocumentedLines) {
  EXPECT_EQ(lines.front(), "# ESPB bridge ready (protocol 1)");
  EXPECT_EQ(count("FLOAT_IDLE"), 1);
  send("STATUS");
  EXPECT_EQ(lines.back(), "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12450 | RSSI: 0" + cfg());

  send("SYRINGE_SET 1.5 10");
  EXPECT_EQ(lines.back(), "ERR refused SYRINGE_SET u=1.5 outside [0, 1]");
  send("FOO");
  EXPECT_EQ(lines.back().rfind("ERR bad_line - unknown command \"FOO\"", 0), 0u);

  send("GO");
  EXPECT_EQ(count("GO_RECVD"), 1);
  EXPECT_EQ(countPrefix("{\"type\":\"pre_descent\",\"company_number\":\"EX01\""), 1);
  EXPECT_EQ(countPrefix("# EX01 0:00:"), 1);
  send("STATUS");
  EXPECT_EQ(lines.back(), "EXECUTING_CMD | AUTO_MODE_NO | CONN_OK | BATTERY: 12450 | RSSI: 0" + cfg());
  send("CLEAR_SD");
  EXPECT_EQ(countPrefix("# busy: ignored CLEAR_SD while executing GO"), 1);
  EXPECT_EQ(count("SIG busy cmd=CLEAR_SD state=executing job=GO"), 1) << "the same fact as data";

  ASSERT_TRUE(waitFor("FLOAT_IDLE_W_DATA", 20 * 60 * 1000));
  rig.run(5000);
  EXPECT_EQ(count("FLOAT_IDLE_W_DATA"), 1) << "heartbeats are not forwarded, only the change";
  send("STATUS");
  EXPECT_EQ(lines.back(), "CONNECTED_W_DATA | AUTO_MODE_NO | CONN_OK | BATTERY: 12450 | RSSI: 0" + cfg());

  const size_t from = lines.size();
  send("LISTENING");
  ASSERT_TRUE(waitFor("STOP_DATA", 60000));
  ASSERT_TRUE(rig.runUntil([&] { return count("FLOAT_IDLE") == 2; }, 5000));
  int records = 0;
  for (size_t i = from; i < lines.size(); ++i)
    records += lines[i].rfind("{\"company_number\":", 0) == 0 ? 1 : 0;
  EXPECT_GE(records, 20);
  send("STATUS");
  EXPECT_EQ(lines.back(), "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12450 | RSSI: 0" + cfg());
}

TEST_F(LinkTest, StopDuringHomingLatchesAndIsReported) {
  send("HOME_MOTOR", 2000);
  EXPECT_EQ(count("HOME_RECVD"), 1);
  send("STOP");
  EXPECT_EQ(count("STOP_RECVD"), 1);
  EXPECT_EQ(countPrefix("# STOP: emergency stop latched (was HOME_MOTOR)"), 1);
  EXPECT_EQ(countPrefix("# homing:aborted by STOP"), 1);
  EXPECT_FALSE(rig.stepper.isRunning());
  send("GO");
  EXPECT_EQ(lines.back(), "ERR refused GO the syringe is not homed; send HOME_MOTOR first");
}

TEST_F(LinkTest, ALinkFailureIsAnErrorLineAndNothingRuns) {
  rig.radio.mode = test::FakeRadio::Mode::Fail;   // ESPA cannot answer...
  espb_radio.mode = test::FakeRadio::Mode::Fail;  // ...and ESPB cannot reach it
  send("GO", 300);
  EXPECT_EQ(lines.back(), "ERR not_delivered GO not delivered to the float");
  send("STATUS", 300);
  EXPECT_EQ(lines.back(), "CONNECTED | AUTO_MODE_NO | CONN_LOST | BATTERY: 12450 | RSSI: 0" + cfg());
}

TEST_F(LinkTest, AnAckThatArrivedButWasNeverConfirmedIsReportedNotCommitted) {
  // ESPB hears ESPA, but ESPA never hears the MAC acks back: it cannot know its ACK arrived, so it
  // does not run the command, while the station has already seen the ACK.
  rig.radio.lose_acks = true;
  const size_t from = lines.size();
  send("TEST_FREQ 800", 1600);
  std::vector<std::string> got(lines.begin() + static_cast<long>(from), lines.end());
  ASSERT_GE(got.size(), 2u);
  EXPECT_EQ(got[0], "TEST_FREQ_RECVD");
  EXPECT_EQ(got[1].rfind("# TEST_FREQ not committed", 0), 0u) << got[1];
  ASSERT_GE(got.size(), 3u);
  EXPECT_EQ(got[2].rfind("SIG not_committed cmd=TEST_FREQ seq=", 0), 0u) << got[2];
  EXPECT_NE(got[2].find(" why=no_delivery_report"), std::string::npos) << got[2];
  EXPECT_NE(rig.console.output.find("SIG not_committed cmd=TEST_FREQ seq="), std::string::npos)
      << "ESPA's console says it too (ack_undelivered)";
  EXPECT_EQ(rig.console.output.find("# commit TEST_FREQ"), std::string::npos) << "it did not run";
  rig.radio.lose_acks = false;
  rig.run(3000);  // more heartbeats with the same verdict: the notice is printed once
  EXPECT_EQ(countPrefix("# TEST_FREQ not committed"), 1);
  EXPECT_EQ(countPrefix("SIG not_committed cmd=TEST_FREQ"), 1);
  // A command whose ACK is confirmed says nothing of the kind.
  send("TEST_FREQ 800", 1000);
  EXPECT_EQ(countPrefix("# TEST_FREQ not committed"), 1);
  EXPECT_NE(rig.console.output.find("# commit TEST_FREQ"), std::string::npos);
}

}  // namespace
}  // namespace fs
