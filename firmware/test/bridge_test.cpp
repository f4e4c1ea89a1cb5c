// ESPB's BridgeApp against a fake radio and USB: lines -> frames, STATUS from the probe's delivery,
// link errors, cached state from ESPA's frames only, idle forwarded once per change.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "bridge/bridge_app.h"
#include "float_common.h"
#include "protocol/frames.h"
#include "support/bridge_rig.h"
#include "support/fakes.h"

namespace fs {
namespace {

// What every STATUS line of this ESPB ends with: the contract it was built from (no float hash: the
// heartbeats these tests craft carry none, as an older ESPA's).
std::string contract() {
  return std::string(status::kContractSuffix) + kContractHash;
}

using test::FakeRadio;

class BridgeTest : public test::BridgeRig {
 protected:
  void run(uint32_t ms, uint32_t step = 1) {
    for (uint32_t t = 0; t < ms; t += step) {
      now += step;
      app.tick(now);
    }
  }
  std::vector<std::string> send(const std::string& line, uint32_t ms = 5) {
    usb.input += line;
    run(ms);
    return usb.takeLines();
  }
  void fromFloat(ReplyKind kind, const char* text, uint8_t flags = 0, uint16_t seq = 0, uint16_t mv = 12450,
                 uint8_t send_id = 0) {
    ReplyFrame f = protocol::makeReply(kind, seq, mv, flags, text);
    f.send_id = send_id;
    const uint8_t* b = reinterpret_cast<const uint8_t*>(&f);
    radio.inbox.emplace_back(b, b + sizeof f);
  }
  CommandFrame lastSent() const {
    CommandFrame f{};
    EXPECT_FALSE(radio.sent.empty());
    if (!radio.sent.empty()) {
      EXPECT_TRUE(decodeCommandFrame(radio.sent.back().data(), radio.sent.back().size(), f));
    }
    return f;
  }
};

TEST_F(BridgeTest, BootStatusIsUnknownAndProbeDeliveryGivesConnOk) {
  radio.mode = FakeRadio::Mode::Fail;
  auto lines = send("STATUS\r\n", 150);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "UNKNOWN | AUTO_MODE_NO | CONN_LOST | BATTERY: 0 | RSSI: 0" + contract());
  // The probe is command 0 with seq 0, retried within the 100 ms window.
  EXPECT_GT(radio.sent.size(), 1u);
  const CommandFrame probe = lastSent();
  EXPECT_EQ(probe.command, 0);
  EXPECT_EQ(probe.seq, 0);

  radio.mode = FakeRadio::Mode::Deliver;
  radio.rssi = -63;
  lines = send("STATUS\n");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "UNKNOWN | AUTO_MODE_NO | CONN_OK | BATTERY: 0 | RSSI: -63" + contract());
}

TEST_F(BridgeTest, StatusIsAnsweredWithin100msWhenTheRadioNeverReports) {
  radio.mode = FakeRadio::Mode::Hold;
  usb.input += "STATUS\n";
  run(99);
  EXPECT_TRUE(usb.takeLines().empty());
  run(3);
  const auto lines = usb.takeLines();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "UNKNOWN | AUTO_MODE_NO | CONN_LOST | BATTERY: 0 | RSSI: 0" + contract());
}

TEST_F(BridgeTest, ForwardsCommandsWithIncrementingSeqAndParameters) {
  EXPECT_TRUE(send("GO\n").empty());
  CommandFrame f = lastSent();
  EXPECT_EQ(f.command, 1);
  EXPECT_EQ(f.seq, 1);
  send("SYRINGE_SET 0.25 12\n");
  f = lastSent();
  EXPECT_EQ(f.command, 15);
  EXPECT_EQ(f.seq, 2);
  EXPECT_FLOAT_EQ(f.payload.f[0], 0.25f);
  EXPECT_FLOAT_EQ(f.payload.f[1], 12.0f);
}

// LOG_FETCH passes through like any command of the table, and its rows (sample rows included) come
// back verbatim, bracketed by DATA_TOTAL and STOP_DATA: ESPB knows nothing of what a replay holds.
TEST_F(BridgeTest, LogFetchIsForwardedAndItsRowsPrintedVerbatim) {
  EXPECT_TRUE(send("LOG_FETCH 1234\n").empty());
  const CommandFrame f = lastSent();
  EXPECT_EQ(f.command, static_cast<uint8_t>(Cmd::LogFetch));
  EXPECT_EQ(args::LogFetch::of(f).from_seq, 1234);
  fromFloat(ReplyKind::Data, "DATA_TOTAL 1 60", 0, 0, 12450, 1);
  fromFloat(ReplyKind::Data, "{\"seq\":1234,\"kind\":\"sample\",\"time_s\":12,\"syringe_u\":0.5}", 0, 0,
            12450, 2);
  fromFloat(ReplyKind::Data, "STOP_DATA", 0, 0, 12450, 3);
  run(5);
  const auto lines = usb.takeLines();
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "DATA_TOTAL 1 60");
  EXPECT_EQ(lines[1], "{\"seq\":1234,\"kind\":\"sample\",\"time_s\":12,\"syringe_u\":0.5}");
  EXPECT_EQ(lines[2], "STOP_DATA");
}

TEST_F(BridgeTest, RetriesAFailedForwardWithTheSameSeqThenReportsTheLinkError) {
  radio.mode = FakeRadio::Mode::Fail;
  const auto lines = send("GO\n", 150);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "ERR not_delivered GO not delivered to the float");
  ASSERT_GT(radio.sent.size(), 2u);
  for (const auto& raw : radio.sent) {
    CommandFrame f{};
    ASSERT_TRUE(decodeCommandFrame(raw.data(), raw.size(), f));
    EXPECT_EQ(f.seq, 1);
  }
  // Delivered on a retry: no error line.
  int attempts = 0;
  radio.mode = FakeRadio::Mode::Deliver;
  radio.deliver_if = [&](const std::vector<uint8_t>&) { return ++attempts >= 3; };
  EXPECT_TRUE(send("GO\n", 150).empty());
  EXPECT_EQ(attempts, 3);
}

TEST_F(BridgeTest, MalformedLinesGetAnErrorLineAndSendNothing) {
  auto lines = send("FOO\n");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("ERR bad_line - unknown command \"FOO\" (valid: GO, LISTENING, ", 0), 0u)
      << lines[0];
  lines = send("TEST_FREQ\n");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "ERR bad_line TEST_FREQ needs 1 parameter: freq (u16 0..65535)");
  lines = send(std::string(120, 'A') + "\n");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "ERR bad_line - line too long (120 characters, max 95)");
  EXPECT_TRUE(send("\r\n\r\n").empty());
  EXPECT_TRUE(radio.sent.empty());
}

TEST_F(BridgeTest, OneFrameInFlightAndQueuedCommandsFollowInOrder) {
  radio.mode = FakeRadio::Mode::Hold;
  usb.input += "GO\n";
  run(1);
  usb.input += "CLEAR_SD\nSTATUS\n";
  run(1);
  EXPECT_EQ(radio.sent.size(), 1u);
  radio.result = hal::SendResult::Delivered;
  radio.mode = FakeRadio::Mode::Deliver;
  run(5);
  ASSERT_EQ(radio.sent.size(), 3u);
  CommandFrame f{};
  ASSERT_TRUE(decodeCommandFrame(radio.sent[1].data(), radio.sent[1].size(), f));
  EXPECT_EQ(f.command, 0) << "the STATUS probe overtakes queued commands";
  ASSERT_TRUE(decodeCommandFrame(radio.sent[2].data(), radio.sent[2].size(), f));
  EXPECT_EQ(f.command, 4);
  EXPECT_EQ(f.seq, 2);
  const auto lines = usb.takeLines();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("UNKNOWN | ", 0), 0u);
}

TEST_F(BridgeTest, CachedStateFollowsOnlyTheFloatsFrames) {
  fromFloat(ReplyKind::Heartbeat, kFloatIdle);
  run(2);
  EXPECT_EQ(usb.takeLines(), std::vector<std::string>{"FLOAT_IDLE"});
  fromFloat(ReplyKind::Heartbeat, kFloatIdle);
  run(2);
  EXPECT_TRUE(usb.takeLines().empty()) << "repeated heartbeats are not forwarded";

  send("GO\n");  // sending a command does not change the cached state
  auto lines = send("STATUS\n");
  EXPECT_EQ(lines.back(), "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12450 | RSSI: 0" + contract());

  fromFloat(ReplyKind::Ack, "GO_RECVD", kFlagExecuting, 1);
  fromFloat(ReplyKind::Ack, "GO_RECVD", kFlagExecuting, 1);  // re-acknowledged retry
  fromFloat(ReplyKind::Data, "{\"type\":\"pre_descent\"}", kFlagExecuting);
  fromFloat(ReplyKind::Log, "EX01 0:00:12 FLOAT 101.3 kpa 0.00 meters", kFlagExecuting);
  run(2);
  lines = usb.takeLines();
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "GO_RECVD");
  EXPECT_EQ(lines[1], "{\"type\":\"pre_descent\"}");
  EXPECT_EQ(lines[2], "# EX01 0:00:12 FLOAT 101.3 kpa 0.00 meters");
  lines = send("STATUS\n");
  EXPECT_EQ(lines.back(), "EXECUTING_CMD | AUTO_MODE_NO | CONN_OK | BATTERY: 12450 | RSSI: 0" + contract());

  fromFloat(ReplyKind::Heartbeat, kFloatIdleWithData, kFlagHasData | kFlagAutoMode, 0, 12001);
  run(2);
  EXPECT_EQ(usb.takeLines(), std::vector<std::string>{"FLOAT_IDLE_W_DATA"});
  lines = send("STATUS\n");
  EXPECT_EQ(lines.back(),
            "CONNECTED_W_DATA | AUTO_MODE_YES | CONN_OK | BATTERY: 12001 | RSSI: 0" + contract());

  fromFloat(ReplyKind::Error, "refused SYRINGE_SET u=1.5 outside [0, 1]", kFlagHasData | kFlagAutoMode);
  run(2);
  EXPECT_EQ(usb.takeLines(), std::vector<std::string>{"ERR refused SYRINGE_SET u=1.5 outside [0, 1]"});
  // A frame outside the grammar names no command: it cannot fail the one in flight by mistake.
  fromFloat(ReplyKind::Error, "GO went wrong", kFlagHasData | kFlagAutoMode);
  run(2);
  EXPECT_EQ(usb.takeLines(), std::vector<std::string>{"ERR refused - GO went wrong"});
  // Nor can it claim a result that is the bridge's to give (a 503 or 504 at the station).
  fromFloat(ReplyKind::Error, "not_delivered GO radio", kFlagHasData | kFlagAutoMode);
  run(2);
  EXPECT_EQ(usb.takeLines(), std::vector<std::string>{"ERR refused - not_delivered GO radio"});
  lines = send("STATUS\n");
  EXPECT_EQ(lines.back().rfind("CONNECTED_W_DATA | ", 0), 0u) << "a rejection leaves the state";
}

TEST_F(BridgeTest, SignalFramesArePrintedVerbatimOnlyWhenGrammatical) {
  fromFloat(ReplyKind::Signal, "SIG busy cmd=CLEAR_SD state=executing job=GO", kFlagExecuting);
  fromFloat(ReplyKind::Signal, "SIG busy cmd=CLEAR SD");              // a space inside a value
  fromFloat(ReplyKind::Signal, "GO_RECVD");                           // not a signal at all
  fromFloat(ReplyKind::Signal, "SIG bench_sample t_ms=1\nGO_RECVD");  // a forged second line
  run(2);
  const auto lines = usb.takeLines();
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "SIG busy cmd=CLEAR_SD state=executing job=GO");
  EXPECT_EQ(lines[1], "# signal frame dropped as a signal: SIG busy cmd=CLEAR SD");
  EXPECT_EQ(lines[2], "# signal frame dropped as a signal: GO_RECVD");
  EXPECT_EQ(lines[3], "# signal frame dropped as a signal: SIG bench_sample t_ms=1?GO_RECVD");
  EXPECT_EQ(send("STATUS\n").back().rfind("EXECUTING_CMD | ", 0), 0u)
      << "flagged executing, like a log frame";
}

TEST_F(BridgeTest, StatusSaysHilWhileTheFloatsDepthIsSimulated) {
  fromFloat(ReplyKind::Heartbeat, kFloatIdle, kFlagSimulated, 0, 12001);
  run(2);
  usb.takeLines();
  EXPECT_EQ(send("STATUS\n").back(),
            "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: 0 | HIL" + contract());
  fromFloat(ReplyKind::Heartbeat, kFloatIdle, 0, 0, 12001);  // SIM_OFF on the float
  run(2);
  usb.takeLines();
  EXPECT_EQ(send("STATUS\n").back(),
            "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: 0" + contract());
}

// The float profile's hash rides behind the heartbeat's idle text; STATUS shows the latest one, after
// ` | HIL`, and an ESPA that sends none (older firmware) leaves the line without it.
TEST_F(BridgeTest, StatusCarriesTheProfileHashFromTheHeartbeat) {
  fromFloat(ReplyKind::Heartbeat, kFloatIdle, 0, 0, 12001);
  run(2);
  usb.takeLines();
  EXPECT_EQ(send("STATUS\n").back(),
            "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: 0" + contract());
  ReplyFrame f = protocol::makeReply(ReplyKind::Heartbeat, 0, 12001, kFlagSimulated, kFloatIdle);
  std::snprintf(f.text + kHeartbeatCfgOffset, sizeof f.text - kHeartbeatCfgOffset, "CFG 0a1b2c3d");
  const uint8_t* b = reinterpret_cast<const uint8_t*>(&f);
  radio.inbox.emplace_back(b, b + sizeof f);
  run(2);
  EXPECT_TRUE(usb.takeLines().empty()) << "the heartbeat itself is still not forwarded";
  EXPECT_EQ(
      send("STATUS\n").back(),
      "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: 0 | HIL | CFG 0a1b2c3d" + contract());
  std::snprintf(f.text + kHeartbeatCfgOffset, sizeof f.text - kHeartbeatCfgOffset, "CFG 0A1B2C3D");
  radio.inbox.emplace_back(b, b + sizeof f);  // not 8 lowercase hex digits: ignored
  run(2);
  EXPECT_EQ(
      send("STATUS\n").back(),
      "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: 0 | HIL | CFG 0a1b2c3d" + contract());
}

// The float's current (INA219) rides behind the hash at kHeartbeatCurrentOffset; STATUS shows the
// latest after ` | CFG`; an ESPA that sends none (the previous release) leaves the line as it was.
TEST_F(BridgeTest, StatusCarriesTheFloatsCurrentFromTheHeartbeat) {
  ReplyFrame f = protocol::makeReply(ReplyKind::Heartbeat, 0, 12001, 0, kFloatIdle);
  std::snprintf(f.text + kHeartbeatCfgOffset, sizeof f.text - kHeartbeatCfgOffset, "CFG 0a1b2c3d");
  const uint8_t* b = reinterpret_cast<const uint8_t*>(&f);
  radio.inbox.emplace_back(b, b + sizeof f);
  run(2);
  usb.takeLines();
  EXPECT_EQ(send("STATUS\n").back(),
            "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: 0 | CFG 0a1b2c3d" + contract());
  std::snprintf(f.text + kHeartbeatCurrentOffset, sizeof f.text - kHeartbeatCurrentOffset, "MA 243");
  radio.inbox.emplace_back(b, b + sizeof f);
  run(2);
  EXPECT_EQ(send("STATUS\n").back(),
            "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: 0 | CFG 0a1b2c3d | CURRENT: 243" +
                contract());
  for (const char* junk : {"MA 2x3", "MA ", "MA 1234567", "ma 5"}) {
    std::memset(f.text + kHeartbeatCurrentOffset, 0, sizeof f.text - kHeartbeatCurrentOffset);
    std::snprintf(f.text + kHeartbeatCurrentOffset, sizeof f.text - kHeartbeatCurrentOffset, "%s", junk);
    radio.inbox.emplace_back(b, b + sizeof f);
    run(2);
    EXPECT_EQ(send("STATUS\n").back(),
              "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: 0 | CFG 0a1b2c3d | CURRENT: 243" +
                  contract())
        << "ignored: " << junk;
  }
}

// ESPA's contract hash rides at kHeartbeatContractOffset; STATUS shows it behind ESPB's own, so the
// station sees a float of another release. Anything but 8 lowercase hex digits is ignored.
TEST_F(BridgeTest, StatusCarriesTheFloatsContractFromTheHeartbeat) {
  ReplyFrame f = protocol::makeReply(ReplyKind::Heartbeat, 0, 12001, 0, kFloatIdle);
  std::snprintf(f.text + kHeartbeatContractOffset, sizeof f.text - kHeartbeatContractOffset, "CT 1234abcd");
  const uint8_t* b = reinterpret_cast<const uint8_t*>(&f);
  radio.inbox.emplace_back(b, b + sizeof f);
  run(2);
  usb.takeLines();
  EXPECT_EQ(send("STATUS\n").back(),
            "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: 0" + contract() + "/1234abcd");
  for (const char* junk : {"CT 1234ABCD", "CT 1234abc", "ct 1234abcd"}) {
    std::memset(f.text + kHeartbeatContractOffset, 0, sizeof f.text - kHeartbeatContractOffset);
    std::snprintf(f.text + kHeartbeatContractOffset, sizeof f.text - kHeartbeatContractOffset, "%s", junk);
    radio.inbox.emplace_back(b, b + sizeof f);
    run(2);
    EXPECT_EQ(send("STATUS\n").back(),
              "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: 0" + contract() + "/1234abcd")
        << "ignored: " << junk;
  }
}

// ESPA resends a frame whose delivery report it missed although the frame arrived: the station must
// see that record once (its download would otherwise fail the in-order check). The same record sent
// by a new replay (LISTENING_FROM after a replug) is a new send and is printed, however soon.
TEST_F(BridgeTest, ADataFrameResentAfterALostDeliveryReportIsPrintedOnce) {
  run(2);
  usb.takeLines();
  const char* first = "{\"seq\":1,\"kind\":\"pre_descent\"}";
  const char* second = "{\"seq\":2,\"kind\":\"judge\"}";
  fromFloat(ReplyKind::Data, first, kFlagExecuting, 0, 12450, 7);
  run(2);
  fromFloat(ReplyKind::Data, first, kFlagExecuting, 0, 12450, 7);  // the resend
  run(2);
  fromFloat(ReplyKind::Data, second, kFlagExecuting, 0, 12450, 8);
  run(2);
  fromFloat(ReplyKind::Data, second, kFlagExecuting, 0, 12450, 9);  // a new replay from seq 2
  run(2);
  const std::vector<std::string> lines = usb.takeLines();
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], first);
  EXPECT_EQ(lines[1], second);
  EXPECT_EQ(lines[2], second);
}

TEST_F(BridgeTest, DropsMalformedFramesFromTheFloat) {
  radio.inbox.push_back(std::vector<uint8_t>(250, 1));
  run(2);
  const auto lines = usb.takeLines();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("# dropped a malformed frame", 0), 0u);
  EXPECT_EQ(send("STATUS\n").back().rfind("UNKNOWN | ", 0), 0u);
}

TEST_F(BridgeTest, LedIsSolidAfterDeliveryAndBlinksAfterAFailure) {
  run(2);
  EXPECT_FALSE(led.on);
  send("STATUS\n");
  EXPECT_TRUE(led.on);
  radio.mode = FakeRadio::Mode::Fail;
  send("STATUS\n", 150);
  int changes = 0;
  bool last = led.on;
  for (int i = 0; i < 400; ++i) {
    run(1);
    if (led.on != last) ++changes;
    last = led.on;
  }
  EXPECT_GE(changes, 4);
}

}  // namespace
}  // namespace fs
