// FloatApp end to end on fakes and a simple pool: a full GO mission, its replay, STOP mid-mission,
// Auto Mode (debounce, two-profile limit, no data wiped), bench commands, the extensions, LEDs.
// Just over 400 lines: 17 end-to-end cases on one rig (FloatApp, fakes, the simple pool) whose set-up
// is the file's first part.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "config.h"
#include "float_common.h"
#include "support/float_rig.h"
#include "support/pool_plant.h"

namespace fs {
namespace {

using test::FakeRadio;
using test::FloatRig;
using test::PoolPlant;
using test::Reply;

class FloatMissionTest : public ::testing::Test {
 protected:
  FloatRig rig;
  PoolPlant pool;
  void SetUp() override {
    rig.boot();
    pool.attach(rig);
  }
  // The seed PID instead of the default cascade, for the tests about the PID and its bench logs.
  void usePid() {
    rig.command("CONTROLLER_SET pid");
    rig.run(600);
  }
  // Gains that hold this pool's neutral point (the seed's PD leaves a 1.7 m offset at u_n = 0.3).
  void tune() {
    usePid();
    rig.command("PARAMS 0.8 0.05 0.8");
    rig.run(600);
  }

  bool sawPrefix(const std::string& prefix, size_t from = 0) const { return countPrefix(prefix, from) > 0; }
  int countPrefix(const std::string& prefix, size_t from = 0) const {
    int n = 0;
    for (size_t i = from; i < rig.all.size(); ++i) n += rig.all[i].text.rfind(prefix, 0) == 0 ? 1 : 0;
    return n;
  }
  int countContaining(const std::string& part, size_t from = 0) const {
    int n = 0;
    for (size_t i = from; i < rig.all.size(); ++i)
      n += rig.all[i].text.find(part) != std::string::npos ? 1 : 0;
    return n;
  }
  bool runUntilIdle(uint32_t max_ms) { return rig.runUntilIdle(max_ms); }
  std::vector<Reply> dataSince(size_t from) const {
    std::vector<Reply> out;
    for (size_t i = from; i < rig.all.size(); ++i) {
      if (rig.all[i].kind == ReplyKind::Data) out.push_back(rig.all[i]);
    }
    return out;
  }
  bool errorSaid(const std::string& text) const {
    for (const Reply& r : rig.all) {
      if (r.kind == ReplyKind::Error && r.text == text) return true;
    }
    return false;
  }
  const std::string& log() { return rig.files.files[config::FLASH_LOG_PATH]; }
};

TEST_F(FloatMissionTest, AFullMissionHoldsBothBandsTwiceAndReplaysOver20JudgePackets) {
  tune();
  rig.command("GO");
  ASSERT_TRUE(runUntilIdle(20 * 60 * 1000));
  EXPECT_TRUE(sawPrefix("mission complete: P1 deep=held shallow=held P2 deep=held shallow=held;"));
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdleWithData);
  EXPECT_LT(pool.top_m, 0.25) << "waits near the surface for recovery";

  const size_t from = rig.all.size();
  rig.command("LISTENING");
  ASSERT_TRUE(runUntilIdle(5 * 60 * 1000));
  const auto data = dataSince(from);
  ASSERT_FALSE(data.empty());
  EXPECT_EQ(data.back().text, kStopData);
  int judge = 0, deep_hold = 0, shallow_hold = 0;
  for (const Reply& r : data) {
    if (r.text.find("\"kind\":\"judge\"") == std::string::npos) continue;
    ++judge;
    deep_hold += r.text.find("\"phase\":\"hold_deep\"") != std::string::npos ? 1 : 0;
    shallow_hold += r.text.find("\"phase\":\"hold_shallow\"") != std::string::npos ? 1 : 0;
  }
  EXPECT_GE(judge, config::MIN_JUDGE_PACKETS);
  EXPECT_EQ(deep_hold, 14);
  EXPECT_EQ(shallow_hold, 14);
  EXPECT_EQ(countPrefix("{\"company_number\":\"EX01\",\"profile_id\":0,\"time_s\":0.00,", from), 1)
      << "the pre-descent row is replayed first";
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdle);
  // The CSV has every 1 Hz sample as well.
  EXPECT_NE(log().find(",sample,"), std::string::npos);
  size_t rows = 0;
  for (char c : log()) rows += c == '\n';
  EXPECT_GT(rows, 200u);
}

TEST_F(FloatMissionTest, StopMidMissionIsLoggedAndLeavesTheSyringeStill) {
  rig.command("GO");
  rig.run(20000);
  rig.command("STOP");
  rig.run(200);
  EXPECT_TRUE(rig.sawText("STOP_RECVD"));
  EXPECT_TRUE(sawPrefix("mission aborted:"));
  EXPECT_NE(log().find(",aborted:stop,"), std::string::npos);
  const int32_t pos = rig.stepper.pos;
  rig.run(3000);
  EXPECT_EQ(rig.stepper.pos, pos);
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdleWithData) << "the partial mission is data to download";
}

TEST_F(FloatMissionTest, AutoModeWaitsForAConfirmedLossThenFliesAtMostTwoProfiles) {
  tune();
  rig.command("PROFILE_SET 3 2.5 0.4 0.33 30 180 120");
  rig.run(600);
  rig.command("GO");  // a first mission whose data is never downloaded
  ASSERT_TRUE(runUntilIdle(30 * 60 * 1000));
  const size_t first_rows = log().size();
  rig.command("SWITCH_AUTO_MODE");
  rig.run(1000);
  ASSERT_TRUE(rig.lastHeartbeat()->flags & kFlagAutoMode);

  // A 6 s outage is a glitch, not a loss.
  rig.radio.mode = FakeRadio::Mode::Fail;
  rig.run(6000);
  rig.radio.mode = FakeRadio::Mode::Deliver;
  rig.run(1000);
  EXPECT_FALSE(sawPrefix("Auto Mode: no link"));

  // A sustained outage starts a mission without any ACK.
  const size_t from = rig.all.size();
  rig.radio.mode = FakeRadio::Mode::Fail;
  rig.run(11000);
  EXPECT_TRUE(sawPrefix("Auto Mode: no link for 10 s", from));
  EXPECT_TRUE(sawPrefix("{\"type\":\"pre_descent\"", from));
  EXPECT_FALSE(rig.sawText("GO_RECVD") && countPrefix("GO_RECVD", from) > 0);
  ASSERT_TRUE(runUntilIdle(30 * 60 * 1000));
  EXPECT_TRUE(sawPrefix("mission complete: P1 deep=held shallow=held P2 deep=held shallow=held;", from));
  EXPECT_FALSE(countContaining(" P3 ", from) > 0) << "at most two profiles";
  EXPECT_EQ(log().compare(0, first_rows, log(), 0, first_rows), 0) << "the unsent first mission is kept";

  // Still no link: no second autonomous mission.
  const size_t after = rig.all.size();
  rig.run(30000);
  EXPECT_FALSE(sawPrefix("{\"type\":\"pre_descent\"", after));
}

TEST_F(FloatMissionTest, BenchCommandsLogTheirRows) {
  usePid();
  rig.command("SYRINGE_SET 0.5 2");
  ASSERT_TRUE(runUntilIdle(5000));
  EXPECT_TRUE(rig.sawText("SYRINGE_SET_RECVD"));
  EXPECT_TRUE(sawPrefix("SYRINGE_SET u=0.5000 target_steps=" + std::to_string(config::uToMotorPos(0.5f)) +
                        " dur=2.0s"));
  EXPECT_TRUE(rig.sawText("SIG bench_begin test=SYRINGE_SET dur_s=2.0 u=0.5000"));
  EXPECT_TRUE(rig.sawText("done"));
  EXPECT_TRUE(rig.sawText("SIG bench_end test=SYRINGE_SET result=done"));
  // One sample signal every 100 ms, as data: t_ms, depth_m (bottom reference) and motor_pos.
  EXPECT_GE(countPrefix("SIG bench_sample t_ms=", 0), 19);
  EXPECT_LE(countPrefix("SIG bench_sample t_ms=", 0), 21);
  EXPECT_GE(countContaining(" depth_m=", 0), 19) << "depth in every sample";

  const size_t from = rig.all.size();
  rig.command("PID_HOLD 1.5 3");
  ASSERT_TRUE(runUntilIdle(6000));
  EXPECT_TRUE(sawPrefix("PID_HOLD depth=1.500 m (bottom) dur=3.0s controller=pid kp=0.1700 ki=0.0000", from));
  EXPECT_TRUE(sawPrefix("SIG bench_begin test=PID_HOLD dur_s=3.0 target_m=1.500 controller=pid", from));
  EXPECT_GE(countPrefix("SIG bench_sample t_ms=", from), 14);  // 5 Hz for 3 s
  EXPECT_LE(countPrefix("SIG bench_sample t_ms=", from), 16);
  EXPECT_GE(countContaining(" u=", from), 14) << "the controller's command in each sample";

  const size_t step_from = rig.all.size();
  rig.command("PID_STEP 1.2");
  rig.run(30000);
  rig.command("STOP");
  rig.run(200);
  EXPECT_TRUE(sawPrefix("PID_STEP depth=1.200 m (bottom) dur=60.0s", step_from));
  EXPECT_TRUE(sawPrefix("SIG bench_begin test=PID_STEP dur_s=60.0 target_m=1.200", step_from));
  EXPECT_GE(countPrefix("SIG bench_sample t_ms=", step_from), 295);  // 10 Hz
  EXPECT_TRUE(sawPrefix("SIG bench_end test=PID_STEP result=aborted cause=stop", step_from));
  EXPECT_TRUE(rig.sawText("aborted by STOP"));
}

TEST_F(FloatMissionTest, TestFreqIsClampedAndTestStepsMovesThatFar) {
  rig.command("TEST_FREQ 5000");
  rig.run(600);
  EXPECT_TRUE(rig.sawText("TEST_FREQ_RECVD"));
  EXPECT_TRUE(sawPrefix("TEST_FREQ 5000 clamped to 1200 steps/s (valid 10..1200)"));
  rig.command("TEST_FREQ 3");
  rig.run(600);
  EXPECT_TRUE(sawPrefix("TEST_FREQ 3 clamped to 10 steps/s"));
  rig.command("TEST_FREQ 600");
  rig.run(600);
  const int32_t before = rig.stepper.pos;
  rig.command("TEST_STEPS 1200");
  rig.run(500);
  EXPECT_TRUE(rig.stepper.isRunning());
  EXPECT_EQ(rig.stepper.speed, 600u);
  ASSERT_TRUE(runUntilIdle(5000));
  EXPECT_EQ(rig.stepper.pos - before, 1200);
  EXPECT_TRUE(sawPrefix("TEST_STEPS done: pos"));
}

TEST_F(FloatMissionTest, BalanceCyclesUntilThePressureRises) {
  rig.command("BALANCE");
  ASSERT_TRUE(runUntilIdle(3 * 60 * 1000));
  EXPECT_TRUE(rig.sawText("CMD3_RECVD"));
  EXPECT_TRUE(sawPrefix("BALANCE complete: pressure"));
  EXPECT_GT(pool.top_m, 0.4);
}

TEST_F(FloatMissionTest, TryUploadOpensThePortalForFiveMinutes) {
  rig.command("TRY_UPLOAD");
  rig.run(1000);
  EXPECT_TRUE(rig.sawText("TRY_UPLOAD_RECVD"));
  EXPECT_TRUE(rig.ota.is_open);
  EXPECT_EQ(rig.ota.log_path, config::FLASH_LOG_PATH);
  EXPECT_EQ(rig.ota.status_json.rfind("{\"type\":\"live\"", 0), 0u);
  EXPECT_GT(rig.ota.polls, 50);
  rig.run(298000);
  EXPECT_TRUE(rig.ota.is_open);
  rig.run(2000);
  EXPECT_FALSE(rig.ota.is_open);
  EXPECT_EQ(rig.ota.closes, 1);
  rig.run(600);
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdle);
}

TEST_F(FloatMissionTest, TryUploadReportsAPortalThatCannotStart) {
  rig.ota.can_open = false;
  rig.command("TRY_UPLOAD");
  rig.run(600);
  EXPECT_TRUE(sawPrefix("TRY_UPLOAD: the access point could not start; ESP-NOW kept"));
}

TEST_F(FloatMissionTest, ProfileSetIsValidatedPersistedAndReadBack) {
  rig.command("PROFILE_SET 1 2.0 0.3 0.2 20 100 90");
  rig.run(600);
  EXPECT_TRUE(rig.sawText("PROFILE_SET_RECVD"));
  rig.command("PROFILE_SET 2 1.0 0.4 0.33 30 180 120");  // shallow band overlaps the deep band
  rig.run(600);
  EXPECT_TRUE(
      errorSaid("refused PROFILE_SET shallow band overlaps the deep band (shallow_top_m + float length + 2 "
                "tolerance must be "
                "below deep_bottom_m)"));
  rig.command("PROFILE_SET 11 2.5 0.4 0.33 30 180 120");
  rig.run(600);
  EXPECT_TRUE(errorSaid("refused PROFILE_SET count=11 outside [1, 10]"));
  rig.command("SURFACE_OFFSET 0.2");
  rig.run(600);
  EXPECT_TRUE(rig.sawText("SURFACE_OFF_RECVD"));

  rig.reboot();
  pool.attach(rig);
  rig.command("PROFILE_GET");
  rig.run(600);
  EXPECT_TRUE(rig.sawText("PROFILE_GET_RECVD"));
  EXPECT_TRUE(rig.sawText(
      "{\"type\":\"profile\",\"count\":1,\"deep_bottom_m\":2.000,\"shallow_top_m\":0.300,\"tolerance_m\":0."
      "200,"
      "\"hold_s\":20.0,\"descent_timeout_s\":100.0,\"ascent_timeout_s\":90.0,\"surface_offset_m\":0.200,"
      "\"company_number\":\"EX01\",\"float_length_m\":0.600}"))
      << "the profile and the surface offset persisted (both fields of the float profile)";
}

TEST_F(FloatMissionTest, CompanyAndTimeSyncShowInThePreDescentPacket) {
  rig.command("COMPANY_SET EX07");
  rig.run(600);
  EXPECT_TRUE(rig.sawText("COMPANY_SET_RECVD"));
  rig.command("TIME_SYNC 1765660302000");  // 2025-12-13 21:11:42 UTC
  rig.run(600);
  EXPECT_TRUE(rig.sawText("TIME_SYNC_RECVD"));
  rig.reboot();  // the company persists, the clock sync does not
  pool.attach(rig);
  rig.command("TIME_SYNC 1765660302000");
  rig.run(100);
  rig.command("GO");
  rig.run(200);
  EXPECT_TRUE(sawPrefix(
      "{\"type\":\"pre_descent\",\"company_number\":\"EX07\",\"time\":\"21:11:42 UTC\",\"utc_ms\":17656603"));
  bool human = false;
  for (const Reply& r : rig.all) {
    human |= r.text.rfind("EX07 21:11:42 UTC ", 0) == 0 && r.text.find(" kpa ") != std::string::npos &&
             r.text.size() > 7 && r.text.compare(r.text.size() - 7, 7, " meters") == 0;
  }
  EXPECT_TRUE(human) << "the rule's example format: EX01 1:51:42 UTC 9.8 kpa 1.00 meters";
  rig.command("STOP");
  rig.run(100);
}

TEST_F(FloatMissionTest, MotionCommandsNeedHomingAndBalanceSaysSo) {
  FloatRig unhomed;
  unhomed.range.valid = false;  // homing fails at boot
  unhomed.boot();
  unhomed.command("BALANCE");
  unhomed.command("GO");
  unhomed.command("TEST_STEPS 10");
  unhomed.run(600);
  std::vector<std::string> errors;
  for (const Reply& r : unhomed.all) {
    if (r.kind == ReplyKind::Error) errors.push_back(r.text);
  }
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0], "refused BALANCE Balance: homing required (send HOME_MOTOR first)");
  EXPECT_EQ(errors[1], "refused GO the syringe is not homed; send HOME_MOTOR first");
  EXPECT_EQ(errors[2], "refused TEST_STEPS the syringe is not homed; send HOME_MOTOR first");
  // HOME_MOTOR once the TOF works again clears it.
  unhomed.range.valid = true;
  unhomed.command("HOME_MOTOR");
  unhomed.run(40000);
  EXPECT_TRUE(unhomed.sawText("HOME_RECVD"));
  unhomed.command("GO");
  unhomed.run(200);
  EXPECT_TRUE(unhomed.sawText("GO_RECVD"));
}

TEST_F(FloatMissionTest, ParamsDebugAndExtUpdateTheController) {
  usePid();
  rig.command("PARAMS 1 0.05 0.5");
  rig.run(600);
  rig.command("PARAMS_EXT 100 0.5");
  rig.run(600);
  rig.command("DEBUG");
  rig.run(600);
  EXPECT_TRUE(rig.sawText("CHNG_PARMS_RECVD"));
  EXPECT_TRUE(rig.sawText("CHNG_PID_EXT_RECVD"));
  EXPECT_TRUE(rig.sawText("DEBUG_MODE_RECVD"));
  EXPECT_TRUE(rig.sawText("debug forwarding on"));
  rig.command("PID_HOLD 1.0 1");
  rig.run(1500);
  EXPECT_TRUE(
      sawPrefix("PID_HOLD depth=1.000 m (bottom) dur=1.0s controller=pid kp=1.0000 ki=0.0500 kd=0.5000 "
                "period=100 alpha_d=0.500"));
}

TEST_F(FloatMissionTest, EspaConsoleTakesBenchCommandsDirectly) {
  rig.console.takeLines();
  rig.console.input += "PARAMS 0.5 0 0.2\r\nSYRINGE_SET 2 1\r\nSTATUS\r\n";
  rig.run(100);
  const auto lines = rig.console.takeLines();
  bool acked = false, rejected = false, status = false;
  for (const auto& l : lines) {
    acked |= l == "CHNG_PARMS_RECVD";
    rejected |= l == "ERR refused SYRINGE_SET u=2 outside [0, 1]";
    status |= l.rfind("# ESPA idle | homed yes", 0) == 0;
  }
  EXPECT_TRUE(acked);
  EXPECT_TRUE(rejected);
  EXPECT_TRUE(status);
}

TEST_F(FloatMissionTest, LedShowsIdleDataAndErrors) {
  rig.run(600);
  EXPECT_EQ(rig.led.g, 255);
  EXPECT_EQ(rig.led.r, 0);
  rig.command("GO");
  rig.run(5000);
  int cyan = 0;
  for (int i = 0; i < 200; ++i) {
    rig.run(10);
    cyan += rig.led.g == 255 && rig.led.b == 255 ? 1 : 0;
  }
  EXPECT_GT(cyan, 50) << "PID control blinks cyan";
  rig.command("STOP");
  int red = 0;
  for (int i = 0; i < 200; ++i) {
    rig.run(10);
    red += rig.led.r == 255 && rig.led.g == 0 ? 1 : 0;
  }
  EXPECT_GT(red, 50) << "latched emergency blinks red";
}

}  // namespace
}  // namespace fs

namespace fs {
namespace {

TEST_F(FloatMissionTest, AFreshFloatFliesTheCascadeController) {
  EXPECT_TRUE(sawPrefix("ESPA boot: protocol 1, company EX01, controller cascade,"));
}

TEST_F(FloatMissionTest, ControllerSetSwitchesPersistsAndRejectsUnknownNames) {
  rig.command("CONTROLLER_SET lqr");
  rig.run(600);
  EXPECT_TRUE(errorSaid("refused CONTROLLER_SET name=\"lqr\" unknown (valid: pid, cascade)"));
  rig.command("CONTROLLER_SET pid");
  rig.run(600);
  EXPECT_TRUE(rig.sawText("CONTROLLER_SET_RECVD"));
  rig.reboot();
  pool.attach(rig);
  EXPECT_TRUE(sawPrefix("ESPA boot: protocol 1, company EX01, controller pid,"));
  rig.command("PID_HOLD 1.0 1");
  rig.run(1500);
  EXPECT_TRUE(sawPrefix("PID_HOLD depth=1.000 m (bottom) dur=1.0s controller=pid"));
}

TEST_F(FloatMissionTest, TheCascadeControllerFliesTheFullMission) {
  rig.command("CONTROLLER_SET cascade");
  rig.run(600);
  rig.command("GO");
  ASSERT_TRUE(runUntilIdle(20 * 60 * 1000));
  EXPECT_TRUE(sawPrefix("mission complete: P1 deep=held shallow=held P2 deep=held shallow=held;"));
}

}  // namespace
}  // namespace fs
