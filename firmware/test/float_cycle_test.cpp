// ESPA's command cycle on fakes: boot to idle, accept -> ACK -> commit only on delivery, busy
// commands ignored, the probe never disturbs a pending command, STOP at any moment, no double
// execution of a retried frame, LISTENING and the has-data flag.
#include <gtest/gtest.h>

#include <string>

#include "config.h"
#include "float_common.h"
#include "support/float_rig.h"

namespace fs {
namespace {

using test::FakeRadio;
using test::FloatRig;
using test::Reply;

class CycleTest : public ::testing::Test {
 protected:
  FloatRig rig;
  void SetUp() override { rig.boot(); }

  bool sawPrefix(const std::string& prefix) const {
    for (const Reply& r : rig.all) {
      if (r.text.rfind(prefix, 0) == 0) return true;
    }
    return false;
  }
  int countPrefix(const std::string& prefix) const {
    int n = 0;
    for (const Reply& r : rig.all) n += r.text.rfind(prefix, 0) == 0 ? 1 : 0;
    return n;
  }
  bool idleAgain() {
    const Reply* hb = rig.lastHeartbeat();
    return hb != nullptr && rig.all.back().kind == ReplyKind::Heartbeat;
  }
  bool runUntilIdle(uint32_t max_ms) { return rig.runUntilIdle(max_ms); }
};

TEST_F(CycleTest, BootHomesThenSendsIdleHeartbeatsEvery500ms) {
  EXPECT_TRUE(sawPrefix("homing:complete"));
  const Reply* hb = rig.lastHeartbeat();
  ASSERT_NE(hb, nullptr);
  EXPECT_EQ(hb->text, kFloatIdle);
  EXPECT_EQ(hb->flags & kFlagHasData, 0);
  const int before = rig.countKind(ReplyKind::Heartbeat);
  rig.run(5000);
  const int beats = rig.countKind(ReplyKind::Heartbeat) - before;
  EXPECT_GE(beats, 9);
  EXPECT_LE(beats, 11);
}

TEST_F(CycleTest, GoIsAcknowledgedCommittedAndEndsIdleWithData) {
  const uint16_t seq = rig.command("GO");
  rig.run(50);
  ASSERT_TRUE(rig.sawText("GO_RECVD"));
  const Reply* ack = nullptr;
  for (const Reply& r : rig.all) {
    if (r.text == "GO_RECVD") ack = &r;
  }
  EXPECT_EQ(ack->kind, ReplyKind::Ack);
  EXPECT_EQ(ack->seq, seq);
  EXPECT_TRUE(ack->flags & kFlagExecuting);
  EXPECT_TRUE(sawPrefix("{\"type\":\"pre_descent\",\"company_number\":\"EX01\",\"time\":\""));
  EXPECT_TRUE(sawPrefix("EX01 0:00:"));
  ASSERT_TRUE(runUntilIdle(20 * 60 * 1000));
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdleWithData);
  EXPECT_TRUE(rig.lastHeartbeat()->flags & kFlagHasData);
}

TEST_F(CycleTest, NotCommittedWhenTheAckIsNotDelivered) {
  rig.radio.mode = FakeRadio::Mode::Fail;
  const uint16_t seq = rig.command("GO");
  rig.run(1500);
  rig.radio.mode = FakeRadio::Mode::Deliver;
  rig.run(1000);
  EXPECT_FALSE(sawPrefix("{\"type\":\"pre_descent\""));
  EXPECT_NE(rig.console.output.find("# GO not committed: its ACK was not delivered within 1000 ms"),
            std::string::npos);
  // Every heartbeat from now on names the dropped command, so ESPB (which may have printed the ACK)
  // can say "not committed" even if some heartbeats are lost.
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdle);
  EXPECT_EQ(rig.lastHeartbeat()->seq, seq);
  EXPECT_NE(rig.lastHeartbeat()->flags & kFlagNotCommitted, 0);
  EXPECT_EQ(rig.files.size(config::FLASH_LOG_PATH), -1) << "nothing was logged";
}

TEST_F(CycleTest, AnAckStillQueuedWhenItsCommandIsDroppedNeverGoesOut) {
  // STOP's ACK retries on a failing radio; the next command's ACK waits in the queue behind it and
  // its 1000 ms run out before it is ever tried: the command is dropped, so that ACK must be too
  // (found by the float_app fuzzer: crashes/float_app-espa_stale_ack).
  rig.radio.mode = FakeRadio::Mode::Fail;
  rig.command("STOP");
  rig.run(20);
  const uint16_t seq = rig.command("TEST_FREQ 800");
  ASSERT_TRUE(rig.runUntil(
      [&] { return rig.console.output.find("# TEST_FREQ not committed") != std::string::npos; }, 3000));
  const size_t decided = rig.all.size();
  rig.radio.mode = FakeRadio::Mode::Deliver;
  rig.run(2000);
  for (size_t i = decided; i < rig.all.size(); ++i) {
    const Reply& r = rig.all[i];
    EXPECT_FALSE(r.kind == ReplyKind::Ack && r.seq == seq) << "a dropped command's ACK went out: " << r.text;
  }
}

TEST_F(CycleTest, ACommandIsCommittedWhenADelayedAckIsDeliveredInTime) {
  rig.radio.mode = FakeRadio::Mode::Hold;
  rig.command("GO");
  rig.run(500);
  EXPECT_FALSE(sawPrefix("{\"type\":\"pre_descent\""));
  rig.probe();  // ESPB's STATUS probe arrives while the ACK is pending
  rig.run(100);
  rig.radio.mode = FakeRadio::Mode::Deliver;
  rig.radio.result = hal::SendResult::Delivered;
  rig.run(100);
  EXPECT_TRUE(sawPrefix("{\"type\":\"pre_descent\""));
}

TEST_F(CycleTest, ProbesNeverDisturbAPendingOrRunningCommand) {
  rig.command("GO");
  for (int i = 0; i < 20; ++i) {
    rig.probe();
    rig.run(100);
  }
  EXPECT_EQ(rig.countText("GO_RECVD"), 1);
  EXPECT_FALSE(sawPrefix("busy:"));
  ASSERT_TRUE(runUntilIdle(20 * 60 * 1000));
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdleWithData);
}

TEST_F(CycleTest, OtherCommandsAreIgnoredWhileExecuting) {
  rig.command("GO");
  rig.run(200);
  rig.command("CLEAR_SD");
  rig.run(100);
  EXPECT_FALSE(rig.sawText("CMD4_RECVD"));
  EXPECT_TRUE(sawPrefix("busy: ignored CLEAR_SD while executing GO"));
  ASSERT_TRUE(runUntilIdle(20 * 60 * 1000));
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdleWithData) << "the ignored CLEAR_SD did not run";
}

TEST_F(CycleTest, CommandsAreIgnoredWhileAwaitingTheAck) {
  rig.radio.mode = FakeRadio::Mode::Hold;
  rig.command("GO");
  rig.run(100);
  rig.command("SWITCH_AUTO_MODE");
  rig.run(100);
  // The log frame queues behind the pending ACK; ESPA's console has it at once.
  EXPECT_NE(rig.console.output.find("# busy: ignored SWITCH_AUTO_MODE while awaiting the ACK of GO"),
            std::string::npos);
}

TEST_F(CycleTest, StopMidGoAbortsLatchesAndReturnsToIdle) {
  rig.command("GO");
  rig.run(2000);
  const uint16_t stop = rig.command("STOP");
  rig.run(100);
  bool acked = false;
  for (const Reply& r : rig.all) acked |= r.kind == ReplyKind::Ack && r.text == "STOP_RECVD" && r.seq == stop;
  EXPECT_TRUE(acked);
  EXPECT_TRUE(sawPrefix("STOP: emergency stop latched (was GO)"));
  EXPECT_FALSE(rig.stepper.isRunning());
  EXPECT_FALSE(rig.stepper.outputs);
  size_t stop_at = 0;
  for (size_t i = 0; i < rig.all.size(); ++i) {
    if (rig.all[i].text == "STOP_RECVD") stop_at = i;
  }
  bool idle_after = false;
  for (size_t i = stop_at; i < rig.all.size(); ++i) idle_after |= rig.all[i].kind == ReplyKind::Heartbeat;
  EXPECT_TRUE(idle_after) << "idle right after STOP";
  // Latched: GO is refused with a reason until HOME_MOTOR.
  rig.command("GO");
  rig.run(100);
  EXPECT_TRUE(sawPrefix("refused GO emergency stop latched (remote stop)"));
}

TEST_F(CycleTest, StopWhileAwaitingTheAckCancelsTheCommand) {
  rig.radio.mode = FakeRadio::Mode::Hold;
  rig.command("GO");
  rig.run(100);
  rig.radio.mode = FakeRadio::Mode::Deliver;
  rig.radio.result = hal::SendResult::Delivered;
  rig.command("STOP");
  rig.run(500);
  EXPECT_TRUE(rig.sawText("STOP_RECVD"));
  EXPECT_FALSE(sawPrefix("{\"type\":\"pre_descent\""));
}

TEST_F(CycleTest, AStopDropsTheQueuedAckOfTheCommandAwaitingIt) {
  // crashes/float_app-espa_stale_ack.stop: COMPANY_SET's ACK waits behind STOP's (held on the air);
  // a second STOP drops COMPANY_SET, and its ACK must not go out once the radio clears.
  rig.radio.mode = FakeRadio::Mode::Hold;
  rig.command("STOP");
  rig.run(20);
  const uint16_t seq = rig.command("COMPANY_SET EX02");
  rig.run(100);
  rig.command("STOP");
  rig.run(20);
  const size_t dropped = rig.all.size();
  rig.radio.mode = FakeRadio::Mode::Deliver;
  rig.radio.result = hal::SendResult::Delivered;
  rig.run(2000);
  for (size_t i = dropped; i < rig.all.size(); ++i)
    EXPECT_FALSE(rig.all[i].kind == ReplyKind::Ack && rig.all[i].seq == seq) << "stale " << rig.all[i].text;
  EXPECT_EQ(rig.console.output.find("# commit COMPANY_SET"), std::string::npos);
}

TEST_F(CycleTest, ARetriedFrameIsReacknowledgedButExecutedOnce) {
  const uint16_t seq = rig.command("GO");
  rig.run(100);
  rig.commandWithSeq("GO", seq);  // ESPB retried: the MAC ACK of the first copy was lost
  rig.run(100);
  EXPECT_EQ(rig.countText("GO_RECVD"), 2);
  EXPECT_EQ(countPrefix("{\"type\":\"pre_descent\""), 1);
  EXPECT_TRUE(sawPrefix("retried GO (seq"));
  // A retry of an instant command that already completed is ignored, not executed again.
  ASSERT_TRUE(runUntilIdle(20 * 60 * 1000));
  const uint16_t am = rig.command("SWITCH_AUTO_MODE");
  rig.run(100);
  rig.commandWithSeq("SWITCH_AUTO_MODE", am);
  rig.run(600);
  EXPECT_TRUE(rig.lastHeartbeat()->flags & kFlagAutoMode) << "toggled once, not twice";
}

TEST_F(CycleTest, OutOfRangeParametersAreRejectedWithAReason) {
  rig.command("SYRINGE_SET 1.5 10");
  rig.run(100);
  bool found = false;
  for (const Reply& r : rig.all)
    found |= r.kind == ReplyKind::Error && r.text == "refused SYRINGE_SET u=1.5 outside [0, 1]";
  EXPECT_TRUE(found);
  EXPECT_FALSE(rig.sawText("SYRINGE_SET_RECVD"));
}

TEST_F(CycleTest, SwitchAutoModeTogglesTheHeartbeatFlag) {
  rig.command("SWITCH_AUTO_MODE");
  rig.run(600);
  EXPECT_TRUE(rig.sawText("SWITCH_AM_RECVD"));
  EXPECT_TRUE(rig.lastHeartbeat()->flags & kFlagAutoMode);
  rig.command("SWITCH_AUTO_MODE");
  rig.run(600);
  EXPECT_FALSE(rig.lastHeartbeat()->flags & kFlagAutoMode);
}

TEST_F(CycleTest, SendPackageRepliesWithOneLivePacket) {
  rig.command("SEND_PACKAGE");
  rig.run(100);
  EXPECT_EQ(countPrefix("{\"type\":\"live\",\"company_number\":\"EX01\","), 1);
  for (const Reply& r : rig.all) {
    if (r.text.rfind("{\"type\":\"live\"", 0) == 0) {
      EXPECT_EQ(r.kind, ReplyKind::Data);
      EXPECT_LT(r.text.size(), kReplyTextLen);
      EXPECT_EQ(r.text.back(), '}') << r.text.size() << ": " << r.text;
    }
  }
}

TEST_F(CycleTest, ListeningReplaysThenStopDataAndClearsHasData) {
  rig.command("GO");
  ASSERT_TRUE(runUntilIdle(20 * 60 * 1000));
  ASSERT_EQ(rig.lastHeartbeat()->text, kFloatIdleWithData);
  const size_t from = rig.all.size();
  rig.command("LISTENING");
  ASSERT_TRUE(runUntilIdle(60000));
  int packets = 0;
  bool stop_seen = false;
  for (size_t i = from; i < rig.all.size(); ++i) {
    const Reply& r = rig.all[i];
    if (r.kind != ReplyKind::Data) continue;
    if (r.text == kStopData) {
      stop_seen = true;
    } else if (r.text.rfind(kDataTotal, 0) == 0) {
      EXPECT_EQ(packets, 0) << "the total comes first";
    } else {
      EXPECT_FALSE(stop_seen) << "no packet after STOP_DATA";
      EXPECT_EQ(r.text.rfind("{\"company_number\":\"EX01\",\"profile_id\":", 0), 0u) << r.text;
      ++packets;
    }
  }
  EXPECT_TRUE(stop_seen);
  EXPECT_GT(packets, 1);
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdle);
}

TEST_F(CycleTest, AnInterruptedReplayKeepsHasData) {
  rig.command("GO");
  ASSERT_TRUE(runUntilIdle(20 * 60 * 1000));
  int data_frames = 0;
  rig.radio.deliver_if = [&](const std::vector<uint8_t>& raw) {
    ReplyFrame f{};
    if (!decodeReplyFrame(raw.data(), raw.size(), f)) return true;
    if (f.kind != static_cast<uint8_t>(ReplyKind::Data)) return true;
    return ++data_frames < 2;  // the second packet never gets through
  };
  rig.command("LISTENING");
  rig.run(2000);
  rig.radio.deliver_if = nullptr;
  rig.run(1000);
  EXPECT_FALSE(rig.sawText(kStopData));
  EXPECT_TRUE(sawPrefix("LISTENING aborted"));
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdleWithData);
}

TEST_F(CycleTest, HasDataSurvivesARebootAndClearsOnlyAfterADownload) {
  rig.command("GO");
  ASSERT_TRUE(runUntilIdle(20 * 60 * 1000));
  rig.reboot();
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdleWithData);
  rig.command("LISTENING");
  ASSERT_TRUE(runUntilIdle(60000));
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdle);
  rig.reboot();
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdle);
}

TEST_F(CycleTest, ClearSdResetsTheLog) {
  rig.command("GO");
  ASSERT_TRUE(runUntilIdle(20 * 60 * 1000));
  rig.command("CLEAR_SD");
  rig.run(600);
  EXPECT_TRUE(rig.sawText("CMD4_RECVD"));
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdle);
  EXPECT_EQ(rig.files.size(config::FLASH_LOG_PATH), -1);
}

}  // namespace
}  // namespace fs
