// Machine signals (protocol/signals.h): each typed emitter writes a line of the one grammar, the
// grammar check rejects what the station would reject, and no NaN ever becomes a value.
#include "protocol/signals.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "float_common.h"
#include "protocol/frames.h"

namespace fs::protocol {
namespace {

std::string check(const char* text) {
  char err[80] = {};
  return checkSignal(text, err, sizeof err) ? "" : err;
}

TEST(SignalsTest, TypedEmittersWriteTheDocumentedLines) {
  char out[kSignalLen];
  formatBusy(out, sizeof out, "CLEAR_SD", BusyState::Executing, "GO");
  EXPECT_STREQ(out, "SIG busy cmd=CLEAR_SD state=executing job=GO");
  formatBusy(out, sizeof out, "GO", BusyState::Booting, "");
  EXPECT_STREQ(out, "SIG busy cmd=GO state=booting");
  formatNotCommitted(out, sizeof out, "TEST_FREQ", 65535, NotCommittedWhy::NoDeliveryReport);
  EXPECT_STREQ(out, "SIG not_committed cmd=TEST_FREQ seq=65535 why=no_delivery_report");
  formatSafeAction(out, sizeof out, SafeAction::Park, "low_battery_9800mv", 0.5625f, true);
  EXPECT_STREQ(out, "SIG safe_action action=park cause=low_battery_9800mv u=0.562 moved=1");
  formatSafeAction(out, sizeof out, SafeAction::MotionBlocked, "boot_under_water", -1.0f, false);
  EXPECT_STREQ(out, "SIG safe_action action=motion_blocked cause=boot_under_water moved=0");

  BenchBegin b;
  b.test = "PID_HOLD";
  b.dur_s = 30.0f;
  b.target_m = 1.5f;
  b.controller = "cascade";
  formatBenchBegin(out, sizeof out, b);
  EXPECT_STREQ(out, "SIG bench_begin test=PID_HOLD dur_s=30.0 target_m=1.500 controller=cascade");
  BenchSample s;
  s.t_ms = 200;
  s.depth_m = 1.25f;
  s.u = 0.5f;
  s.motor_pos = -1200;
  formatBenchSample(out, sizeof out, s);
  EXPECT_STREQ(out, "SIG bench_sample t_ms=200 depth_m=1.250 u=0.5000 motor_pos=-1200");
  formatBenchEnd(out, sizeof out, "SYRINGE_SET", BenchResult::AbortedByTofGuard);
  EXPECT_STREQ(out, "SIG bench_end test=SYRINGE_SET result=aborted cause=tof_guard");
  formatBenchEnd(out, sizeof out, "PID_STEP", BenchResult::Done);
  EXPECT_STREQ(out, "SIG bench_end test=PID_STEP result=done");
  formatJobBegin(out, sizeof out, "homing", JobCause::Boot, -1.0f, 26.84f);
  EXPECT_STREQ(out, "SIG job job=homing phase=begin cause=boot expect_s=26.8");
  formatJobBegin(out, sizeof out, "homing", JobCause::Boot, 4.02f, 26.84f);
  EXPECT_STREQ(out, "SIG job job=homing phase=running cause=boot elapsed_s=4.0 expect_s=26.8");
  formatJobBegin(out, sizeof out, "homing", JobCause::Command, -1.0f, -1.0f);
  EXPECT_STREQ(out, "SIG job job=homing phase=begin cause=command");
  formatJobEnd(out, sizeof out, "homing", JobResult::Failed);
  EXPECT_STREQ(out, "SIG job job=homing phase=end result=failed");
}

TEST(SignalsTest, EveryEmittedLinePassesTheGrammarCheck) {
  char out[kSignalLen];
  formatBusy(out, sizeof out, "SYRINGE_SET", BusyState::AwaitingAck, "SYRINGE_SET");
  EXPECT_EQ(check(out), "");
  formatSafeAction(out, sizeof out, SafeAction::SlowSink, "bar02_stuck", 0.53f, true);
  EXPECT_EQ(check(out), "");
  BenchSample s;
  formatBenchSample(out, sizeof out, s);
  EXPECT_EQ(check(out), "");
}

TEST(SignalsTest, ANonFiniteNumberIsLeftOutNeverWrittenAsNan) {
  char out[kSignalLen];
  BenchSample s;
  s.t_ms = 100;
  s.depth_m = std::numeric_limits<float>::quiet_NaN();  // no depth reading
  s.u = 0.25f;
  s.motor_pos = 7;
  formatBenchSample(out, sizeof out, s);
  EXPECT_STREQ(out, "SIG bench_sample t_ms=100 u=0.2500 motor_pos=7");
  SignalWriter w(out, sizeof out, "bench_sample");
  w.number("depth_m", std::numeric_limits<double>::infinity(), 3).integer("t_ms", 1);
  EXPECT_STREQ(w.text(), "SIG bench_sample t_ms=1");
}

TEST(SignalsTest, AValueOutsideTheCharsetIsMadeSafeAndTooMuchIsLeftOut) {
  char out[kSignalLen];
  SignalWriter w(out, sizeof out, "busy");
  w.token("cmd", "A B\nC=D");
  EXPECT_STREQ(w.text(), "SIG busy cmd=A_B_C_D");
  EXPECT_TRUE(w.ok());
  w.token("job", std::string(kSignalValueLen + 1, 'x').c_str());  // longer than a value may be
  EXPECT_STREQ(w.text(), "SIG busy cmd=A_B_C_D");
  EXPECT_FALSE(w.ok());

  char small[24];
  SignalWriter tight(small, sizeof small, "busy");
  tight.token("cmd", "CLEAR_SD").token("state", "executing");
  EXPECT_STREQ(small, "SIG busy cmd=CLEAR_SD") << "a field that does not fit is left out whole";
  EXPECT_FALSE(tight.ok());
  EXPECT_EQ(check(small), "");
}

TEST(SignalsTest, TheGrammarCheckRejectsMalformedLinesWithAReason) {
  EXPECT_EQ(check("SIG busy cmd=GO"), "");
  EXPECT_EQ(check("SIG busy"), "");
  EXPECT_EQ(check("# busy: ignored GO"), "does not start with SIG");
  EXPECT_EQ(check("SIG Busy cmd=GO"), "the type must start with a-z");
  EXPECT_EQ(check("SIG busy  cmd=GO"), "a key must start with a-z");
  EXPECT_EQ(check("SIG busy cmd"), "a field is key=value");
  EXPECT_EQ(check("SIG busy cmd="), "a value is 1..32 characters");
  EXPECT_EQ(check("SIG busy cmd=GO cmd=STOP"), "a key appears twice");
  EXPECT_EQ(check("SIG busy cmd=\"GO\""), "a value is 1..32 characters");
  EXPECT_EQ(check("SIG busy cmd=G\"O"), "a value holds only A-Z a-z 0-9 _ . + -");
  EXPECT_EQ(check(("SIG busy cmd=" + std::string(kSignalLen, 'A')).c_str()), "longer than a signal line");
  EXPECT_EQ(check(nullptr), "does not start with SIG");
}

TEST(SignalsTest, ASignalFrameIsAKnownReplyKindAndTheNextIsNot) {
  ReplyFrame f = makeReply(ReplyKind::Signal, 0, 12000, 0, "SIG busy cmd=GO state=booting");
  ReplyFrame out{};
  ASSERT_TRUE(decodeReplyFrame(reinterpret_cast<const uint8_t*>(&f), sizeof f, out));
  EXPECT_EQ(out.kind, static_cast<uint8_t>(ReplyKind::Signal));
  EXPECT_STREQ(out.text, "SIG busy cmd=GO state=booting");
  f.kind = static_cast<uint8_t>(ReplyKind::Signal) + 1;
  EXPECT_FALSE(decodeReplyFrame(reinterpret_cast<const uint8_t*>(&f), sizeof f, out));
}

}  // namespace
}  // namespace fs::protocol
