// Regression tests for the defects the fuzzers found (/tmp/fs-status/fuzz.md, reproducers in
// firmware/fuzz/crashes/): bytes that must not pass ESPB's parser, frame text that must not forge a
// station line, text parameters ESPA must refuse, retries that must match their payload, a TEST_STEPS
// target that must not wrap, and mission-log rows that must neither come back to life nor replay as
// a wrong number.
// Over 400 lines: 20 regressions, one section per fuzz target that found them, each beside the
// reproducer it replays; a file per target would scatter the one list of findings.
#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bridge/bridge_app.h"
#include "config.h"
#include "float_common.h"
#include "mission_log/mission_log.h"
#include "mission_log/record.h"
#include "motion/motion.h"
#include "protocol/command_line.h"
#include "protocol/frames.h"
#include "protocol/params.h"
#include "protocol/safe_text.h"
#include "support/bridge_rig.h"
#include "support/fakes.h"
#include "support/float_rig.h"

namespace fs {
namespace {

using protocol::LineKind;

protocol::ParsedLine parseBytes(const std::string& s) {
  return protocol::parseCommandLine(s.data(), s.size());
}

bool hasControlChar(const std::string& s) {
  for (char c : s) {
    if (protocol::isControlChar(c)) return true;
  }
  return false;
}

// ---- 1. espb_nul_in_token ------------------------------------------------------------------------

TEST(FuzzRegression, ParserRejectsNulAndControlBytesWithTheirPosition) {
  // The reproducer: "COMPANY_SET " + NUL used to parse as a command with an empty company.
  auto r = parseBytes(std::string("COMPANY_SET \0", 13));
  ASSERT_EQ(r.kind, LineKind::Error);
  EXPECT_STREQ(r.error,
               "control character 0x00 at column 13 (valid: printable characters, tokens separated by spaces "
               "or tabs)");
  // "EX" + NUL + "01" used to be accepted as company "EX"; "1" + NUL as the number 1.
  EXPECT_EQ(parseBytes(std::string("COMPANY_SET EX\0"
                                   "01",
                                   17))
                .kind,
            LineKind::Error);
  EXPECT_EQ(parseBytes(std::string("TEST_FREQ 1\0", 12)).kind, LineKind::Error);
  EXPECT_EQ(parseBytes(std::string("\0GO", 3)).kind, LineKind::Error);
  r = parseBytes("GO\x1b[2J");
  ASSERT_EQ(r.kind, LineKind::Error);
  EXPECT_NE(std::string(r.error).find("0x1B at column 3"), std::string::npos) << r.error;
  EXPECT_EQ(parseBytes("SYRINGE_SET 0.5\x7f 10").kind, LineKind::Error);
  // Separators and line endings stay valid.
  EXPECT_EQ(parseBytes("SYRINGE_SET\t0.5 10\r").kind, LineKind::Command);
  // The error never echoes the control byte itself.
  EXPECT_FALSE(hasControlChar(parseBytes(std::string("FOO\0\n", 5)).error));
}

// ---- 2. espb_line_injection ----------------------------------------------------------------------

class BridgeLines : public test::BridgeRig {
 protected:
  // A frame as an older or faulty ESPA could send it: built by hand, not through makeReply (which
  // cleans the text on ESPA's side).
  void push(ReplyKind kind, const std::string& text, uint16_t seq = 0) {
    ReplyFrame f;
    std::memset(&f, 0, sizeof f);
    f.version = kProtocolVersion;
    f.kind = static_cast<uint8_t>(kind);
    f.seq = seq;
    std::memcpy(f.text, text.data(), text.size());
    const uint8_t* b = reinterpret_cast<const uint8_t*>(&f);
    radio.inbox.emplace_back(b, b + sizeof f);
    now += 2;
    app.tick(now);
  }
  std::vector<std::string> fromFloat(ReplyKind kind, const std::string& text, uint16_t seq = 0) {
    push(kind, text, seq);
    return usb.takeLines();
  }
};

TEST_F(BridgeLines, AFrameIsAlwaysExactlyOneLineWhateverItsText) {
  // The reproducer: a Log frame "x\nGO_RECVD" printed "# x" and a forged "GO_RECVD" ACK line.
  EXPECT_EQ(fromFloat(ReplyKind::Log, "x\nGO_RECVD"), std::vector<std::string>{"# x?GO_RECVD"});
  EXPECT_EQ(fromFloat(ReplyKind::Error, "refused GO bad\r\nSTOP_DATA"),
            std::vector<std::string>{"ERR refused - refused GO bad??STOP_DATA"});  // not in the grammar
  EXPECT_EQ(fromFloat(ReplyKind::Error, "bad\r\nSTOP_DATA"),
            std::vector<std::string>{"ERR refused - bad??STOP_DATA"});
  EXPECT_EQ(fromFloat(ReplyKind::Data, "{\"a\":\"\x1b\"}\rFLOAT_IDLE"),
            std::vector<std::string>{"{\"a\":\"?\"}?FLOAT_IDLE"});
  EXPECT_EQ(fromFloat(ReplyKind::Ack, "GO_RECVD\n", 9), std::vector<std::string>{"GO_RECVD?"});
  // The raw bytes: nothing but the final "\r\n" ends a line.
  push(ReplyKind::Log, "a\rb\nc\td\x7f");
  EXPECT_EQ(usb.output.find_first_of("\r\n"), usb.output.size() - 2) << usb.output;
}

TEST_F(BridgeLines, ALineWithANulByteIsRejectedAndNotForwarded) {
  usb.input += std::string("COMPANY_SET \0\n", 14);
  for (int i = 0; i < 5; ++i) app.tick(++now);
  const auto lines = usb.takeLines();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("ERR bad_line - control character 0x00 at column 13", 0), 0u) << lines[0];
  EXPECT_TRUE(radio.sent.empty());
}

TEST(FuzzRegression, EspaRepliesCarryNoControlCharacters) {
  const ReplyFrame f = protocol::makeReply(ReplyKind::Log, 0, 0, 0, "company a\nGO_RECVD\r\x01 saved");
  EXPECT_STREQ(f.text, "company a?GO_RECVD?? saved");
}

// ---- 3.-5. espa_text_charset, espa_json_injection, espa_echoes_control_chars ----------------------

CommandFrame textFrame(Cmd cmd, const char* text, size_t len, uint16_t seq) {
  CommandFrame f;
  std::memset(&f, 0, sizeof f);
  f.version = kProtocolVersion;
  f.command = static_cast<uint8_t>(cmd);
  f.seq = seq;
  std::memcpy(f.payload.text, text, len);
  return f;
}

TEST(FuzzRegression, EspaChecksTheTextCharsetAndNamesTheByte) {
  const CommandSpec& spec = *findCommand(Cmd::CompanySet);
  char err[200] = {};
  // The reproducer: 'a' '"' 'b' was ACKed and persisted.
  EXPECT_FALSE(protocol::checkParamRanges(textFrame(Cmd::CompanySet, "a\"b", 3, 1), spec, err, sizeof err));
  EXPECT_STREQ(
      err, "company: byte 0x22 at position 2 is not allowed (valid: 1..15 characters of A-Z a-z 0-9 _ -)");
  EXPECT_FALSE(protocol::checkParamRanges(textFrame(Cmd::CompanySet, "a\nGO", 4, 1), spec, err, sizeof err));
  EXPECT_FALSE(hasControlChar(err)) << err;
  EXPECT_FALSE(protocol::checkParamRanges(textFrame(Cmd::CompanySet, "EX 01", 5, 1), spec, err, sizeof err));
  EXPECT_FALSE(
      protocol::checkParamRanges(textFrame(Cmd::CompanySet, "\xc3\xa9", 2, 1), spec, err, sizeof err));
  EXPECT_TRUE(protocol::checkParamRanges(textFrame(Cmd::CompanySet, "EX_01-b", 7, 1), spec, err, sizeof err))
      << err;
  // Length is still checked: empty and 16 characters are refused.
  EXPECT_FALSE(protocol::checkParamRanges(textFrame(Cmd::CompanySet, "", 0, 1), spec, err, sizeof err));
  EXPECT_FALSE(protocol::checkParamRanges(textFrame(Cmd::CompanySet, "ABCDEFGHIJKLMNOP", 16, 1), spec, err,
                                          sizeof err));
}

TEST(FuzzRegression, JsonEscapeKeepsAStringAString) {
  char out[32];
  EXPECT_EQ(protocol::jsonEscape("a\"b\\c\n", out, sizeof out), 13u);
  EXPECT_STREQ(out, "a\\\"b\\\\c\\u000a");
  // Cut to fit without splitting an escape.
  char small[4];
  protocol::jsonEscape("ab\"c", small, sizeof small);
  EXPECT_STREQ(small, "ab");
}

class FloatRegression : public ::testing::Test {
 protected:
  test::FloatRig rig;
  void SetUp() override { rig.boot(); }

  void deliver(const CommandFrame& f) {
    const uint8_t* b = reinterpret_cast<const uint8_t*>(&f);
    rig.radio.inbox.emplace_back(b, b + sizeof f);
  }
  std::vector<test::Reply> since(size_t from, ReplyKind kind) const {
    std::vector<test::Reply> out;
    for (size_t i = from; i < rig.all.size(); ++i) {
      if (rig.all[i].kind == kind) out.push_back(rig.all[i]);
    }
    return out;
  }
  bool logged(const std::string& prefix, size_t from = 0) const {
    for (size_t i = from; i < rig.all.size(); ++i) {
      if (rig.all[i].kind == ReplyKind::Log && rig.all[i].text.rfind(prefix, 0) == 0) return true;
    }
    return false;
  }
  std::string profileCompany() {
    const size_t from = rig.all.size();
    rig.command("PROFILE_GET");
    rig.run(600);
    for (const test::Reply& r : since(from, ReplyKind::Data)) {
      const size_t at = r.text.find("\"company_number\":\"");
      if (at == std::string::npos) continue;
      const size_t start = at + 18;
      return r.text.substr(start, r.text.find('"', start) - start);
    }
    ADD_FAILURE() << "no profile packet";
    return "";
  }
};

TEST_F(FloatRegression, AFrameWithAQuoteInTheCompanyIsRefusedAndNothingIsSaved) {
  const size_t from = rig.all.size();
  deliver(textFrame(Cmd::CompanySet, "a\"b", 3, 1));  // crashes/float_app-espa_text_charset
  rig.run(600);
  EXPECT_FALSE(rig.sawText("COMPANY_SET_RECVD"));
  const auto errors = since(from, ReplyKind::Error);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].text.rfind("refused COMPANY_SET company: byte 0x22 at position 2 is not allowed", 0),
            0u);
  EXPECT_EQ(rig.settings.values.count("company"), 0u);
  // PROFILE_GET stays one valid JSON object with the old company (crashes/float_app-espa_json_injection).
  EXPECT_EQ(profileCompany(), config::COMPANY_NUMBER);
}

TEST_F(FloatRegression, NoEventOrErrorEchoesAControlCharacter) {
  // crashes/float_app-espa_echoes_control_chars: a company and a controller name with a line break.
  deliver(textFrame(Cmd::CompanySet, "a\nGO_RECVD", 10, 1));
  rig.run(600);
  deliver(textFrame(Cmd::ControllerSet, "x\r\ny", 4, 2));
  rig.run(600);
  EXPECT_EQ(rig.countKind(ReplyKind::Error), 2);
  for (const test::Reply& r : rig.all) EXPECT_FALSE(hasControlChar(r.text)) << r.text;
  EXPECT_FALSE(rig.sawText("GO_RECVD"));
  EXPECT_EQ(rig.console.output.find("GO_RECVD\r\n"), std::string::npos) << "console line forged";
}

TEST_F(FloatRegression, TheProfilePacketStaysWholeWithTheLongestCompanyAndWidestValues) {
  // Found once espa_json_injection was no longer tolerated (crashes/float_app-espa_profile_json_cut):
  // 242 characters were cut to the frame's 239, losing the closing brace.
  rig.command("COMPANY_SET ABCDEFGHIJKLMNO");
  rig.run(600);
  rig.command("PROFILE_SET 10 5 0 1 600 900 900");
  rig.run(600);
  ASSERT_TRUE(rig.sawText("PROFILE_SET_RECVD"));
  const size_t from = rig.all.size();
  rig.command("PROFILE_GET");
  rig.run(600);
  const auto data = since(from, ReplyKind::Data);
  ASSERT_EQ(data.size(), 1u);
  EXPECT_EQ(data[0].text.rfind("{\"type\":\"profile\",\"count\":10,", 0), 0u) << data[0].text;
  EXPECT_NE(data[0].text.find("\"hold_s\":600.0,"), std::string::npos) << data[0].text;
  const std::string end = "\"company_number\":\"ABCDEFGHIJKLMNO\"}";
  ASSERT_GE(data[0].text.size(), end.size());
  EXPECT_EQ(data[0].text.substr(data[0].text.size() - end.size()), end) << data[0].text;
}

TEST(FuzzRegressionSettings, ACompanyStoredWithBadCharactersIsNotLoaded) {
  test::FloatRig rig;
  const std::string bad = "a\"b";
  rig.settings.put("company", bad.data(), bad.size());  // saved by a firmware without the check
  rig.boot();
  rig.command("PROFILE_GET");
  rig.run(600);
  bool seen = false;
  for (const test::Reply& r : rig.all) {
    if (r.kind != ReplyKind::Data) continue;
    seen = true;
    EXPECT_NE(r.text.find("\"company_number\":\"EX01\""), std::string::npos) << r.text;
  }
  EXPECT_TRUE(seen);
}

// ---- 6. espa_retry_payload -----------------------------------------------------------------------

TEST_F(FloatRegression, ARetryMustMatchSeqCommandAndPayload) {
  rig.commandWithSeq("SYRINGE_SET 0.5 10", 5);
  rig.run(300);
  ASSERT_EQ(rig.countText("SYRINGE_SET_RECVD"), 1);
  ASSERT_TRUE(logged("SYRINGE_SET u=0.5000"));
  // ESPB rebooted (seq back to the same number) and the station sends a different SYRINGE_SET:
  // it is not the running command's retry, so it is not acknowledged.
  const size_t from = rig.all.size();
  rig.commandWithSeq("SYRINGE_SET 0.9 10", 5);
  rig.run(300);
  EXPECT_EQ(rig.countText("SYRINGE_SET_RECVD"), 1);
  EXPECT_TRUE(logged("busy: ignored SYRINGE_SET while executing SYRINGE_SET", from));
  // A true retry (same bytes) is still re-acknowledged and not executed again.
  rig.commandWithSeq("SYRINGE_SET 0.5 10", 5);
  rig.run(300);
  EXPECT_EQ(rig.countText("SYRINGE_SET_RECVD"), 2);
  EXPECT_TRUE(logged("retried SYRINGE_SET (seq 5) re-acknowledged, not executed again", from));
  EXPECT_FALSE(logged("SYRINGE_SET u=0.9000", from));
}

TEST_F(FloatRegression, ANewPayloadWithTheSeqOfACommandAwaitingItsAckSupersedesIt) {
  // crashes/float_app-espa_retry_payload.superseded: the old command's ACK was still being retried
  // when ESPB (restarted) sent another COMPANY_SET with the same seq, and was taken for its ACK.
  rig.radio.mode = test::FakeRadio::Mode::Fail;
  rig.commandWithSeq("COMPANY_SET OLD1", 9);
  rig.run(100);
  ASSERT_FALSE(logged("company number")) << "the ACK is not delivered: nothing committed yet";
  const size_t from = rig.all.size();
  rig.radio.mode = test::FakeRadio::Mode::Deliver;
  rig.commandWithSeq("COMPANY_SET NEW2", 9);
  rig.run(600);
  EXPECT_TRUE(logged("COMPANY_SET (seq 9) superseded before its ACK was delivered", from));
  EXPECT_TRUE(logged("company number NEW2", from));
  EXPECT_FALSE(logged("company number OLD1"));
  EXPECT_EQ(profileCompany(), "NEW2");
}

TEST_F(FloatRegression, WhenIdleANewPayloadWithAReusedSeqIsExecuted) {
  rig.commandWithSeq("PARAMS 0.5 0 0", 7);
  rig.run(300);
  ASSERT_TRUE(logged("PID gains kp=0.5000"));
  // Within the 2-s duplicate window: the same seq with other gains is a new command...
  rig.commandWithSeq("PARAMS 0.7 0 0", 7);
  rig.run(300);
  EXPECT_EQ(rig.countText("CHNG_PARMS_RECVD"), 2);
  EXPECT_TRUE(logged("PID gains kp=0.7000"));
  // ...while the same bytes again are a retry, ignored.
  const size_t from = rig.all.size();
  rig.commandWithSeq("PARAMS 0.7 0 0", 7);
  rig.run(300);
  EXPECT_TRUE(logged("retried PARAMS (seq 7) already handled, ignored", from));
  EXPECT_FALSE(logged("PID gains", from));
}

// ---- 7. motion_target_overflow -------------------------------------------------------------------

TEST(FuzzRegressionMotion, RelativeTargetsAreClampedToTheTravelNeverWrapped) {
  test::FakeStepper stepper;
  test::FakeRange range{stepper};
  espa::Motion motion{stepper, range};
  motion.begin();
  motion.startHoming(0);
  uint32_t now = 0;
  while (motion.homingStatus() == espa::HomingStatus::Running && now < 60000) {
    now += 10;
    stepper.advance(10);
    motion.tick(now);
  }
  ASSERT_TRUE(motion.homed());
  stepper.pos = stepper.target = 2000;
  const int32_t lo = config::MOTOR_INVERT_LOGICAL ? -config::MOTOR_MAX_STEPS : 0;
  const int32_t hi = config::MOTOR_INVERT_LOGICAL ? 0 : config::MOTOR_MAX_STEPS;
  EXPECT_EQ(motion.relativeTarget(INT32_MAX), hi);  // 2000 + INT32_MAX used to wrap negative
  EXPECT_EQ(motion.relativeTarget(INT32_MIN), lo);
  EXPECT_EQ(motion.relativeTarget(100), 2100);
  ASSERT_TRUE(motion.moveRelative(INT32_MAX, 1000));
  EXPECT_EQ(stepper.target, hi);
}

TEST_F(FloatRegression, TestStepsBeyondTheTravelIsClampedAndSaysSo) {
  rig.command("TEST_STEPS 2000");  // crashes/float_app-motion_target_overflow
  ASSERT_TRUE(rig.runUntil([&] { return logged("TEST_STEPS done"); }, 10000));
  const int32_t from_pos = rig.stepper.pos;
  const size_t from = rig.all.size();
  rig.command("TEST_STEPS 2147483647");
  rig.run(300);
  EXPECT_TRUE(rig.sawText("TEST_STEPS_RECVD"));
  char expected[96];
  std::snprintf(expected, sizeof expected, "TEST_STEPS 2147483647 clamped to %ld steps: target pos %ld",
                static_cast<long>(config::MOTOR_MAX_STEPS - from_pos),
                static_cast<long>(config::MOTOR_MAX_STEPS));
  EXPECT_TRUE(logged(expected, from)) << expected;
  EXPECT_EQ(rig.stepper.target, config::MOTOR_MAX_STEPS);
  EXPECT_GE(rig.stepper.pos, from_pos) << "the motor ran the other way";
}

// ---- 8. log_torn_row -----------------------------------------------------------------------------

constexpr const char* kLogPath = "/mission/current_profile.csv";

mission_log::Record judge(uint32_t seq, float t) {
  mission_log::Record r;
  mission_log::setCompany(r, "EX01");
  mission_log::setPhase(r, "hold_deep");
  r.profile_id = 1;
  r.seq = seq;
  r.time_s = t;
  r.depth_m = r.depth_bottom_m = 2.5f;
  r.kind = mission_log::RecordKind::Judge;
  return r;
}

std::string csvRow(const mission_log::Record& r) {
  char row[mission_log::kMaxRowLen + 8];
  const size_t n = mission_log::formatCsvRow(r, row, sizeof row);
  return std::string(row, n);
}

std::vector<uint32_t> replaySeqs(mission_log::MissionLog& log, uint32_t* skipped = nullptr) {
  std::vector<uint32_t> seqs;
  mission_log::MissionLog::Reader reader(log);
  mission_log::Record r;
  while (reader.next(r)) seqs.push_back(r.seq);
  if (skipped != nullptr) *skipped = reader.skipped();
  return seqs;
}

class TornRow : public ::testing::TestWithParam<size_t> {};  // bytes of the line ending lost

TEST_P(TornRow, ARowMissingItsLineEndingStaysSkippedAndItsSeqIsNeverReplayedTwice) {
  test::MemFileStore files;
  test::MemKeyValue kv;
  std::string file = mission_log::kCsvHeader;
  for (uint32_t s = 1; s <= 3; ++s) file += csvRow(judge(s, 5.0f * s));
  const std::string row4 = csvRow(judge(4, 20.0f));
  file += row4.substr(0, row4.size() - GetParam());  // crashes/mission_log-log_torn_row
  files.files[kLogPath] = file;

  mission_log::MissionLog log(files, kv, kLogPath);
  log.begin();
  EXPECT_EQ(log.recordCount(), 3u);
  EXPECT_EQ(log.lastSeq(), 3u);
  EXPECT_EQ(files.files[kLogPath].compare(0, file.size(), file), 0) << "stored bytes changed";
  EXPECT_EQ(files.files[kLogPath].back(), '\n');
  uint32_t skipped = 0;
  EXPECT_EQ(replaySeqs(log, &skipped), (std::vector<uint32_t>{1, 2, 3})) << "the torn row came back";
  EXPECT_EQ(skipped, 1u);

  mission_log::Record fresh = judge(0, 25.0f);
  ASSERT_TRUE(log.append(fresh));
  EXPECT_EQ(fresh.seq, 4u);
  // After a reboot too: the sealed fragment stays unreadable, every replayed seq is unique.
  mission_log::MissionLog again(files, kv, kLogPath);
  again.begin();
  EXPECT_EQ(replaySeqs(again, &skipped), (std::vector<uint32_t>{1, 2, 3, 4}));
  EXPECT_EQ(skipped, 1u);
  EXPECT_EQ(again.lastSeq(), 4u);
}

INSTANTIATE_TEST_SUITE_P(FuzzRegression, TornRow, ::testing::Values(1u, 2u, 7u));

// ---- 9. log_float_range --------------------------------------------------------------------------

// A row with the CRC recomputed, as the fuzzer's row mode builds it.
std::string withCrc(const std::string& body) {
  char crc[8];
  std::snprintf(crc, sizeof crc, "%04X", static_cast<unsigned>(mission_log::crc16(body.data(), body.size())));
  return body + crc;
}

bool parses(const std::string& body) {
  const std::string row = withCrc(body);
  mission_log::Record r;
  return mission_log::parseCsvRow(row.data(), row.size(), r);
}

TEST(FuzzRegression, StoredValuesOutsideTheirColumnAreRejected) {
  const std::string tail = ",113.25,2.48,hold_deep,1.90,7,0.5120,1,judge,1.98,2.48,0,";
  EXPECT_TRUE(parses("EX01,1,5.00" + tail));
  EXPECT_FALSE(parses("EX01,1,1e39" + tail));    // crashes/mission_log-log_float_range: read as inf
  EXPECT_FALSE(parses("EX01,1,3.9e37" + tail));  // ...-log_float_range.packet: fits no frame
  EXPECT_FALSE(parses("EX01,1,nan" + tail));
  EXPECT_FALSE(parses("EX01,1,-5.00" + tail));  // time never runs backwards
  EXPECT_FALSE(parses("EX01,1,5.00,1e6,2.48,hold_deep,1.90,7,0.5120,1,judge,1.98,2.48,0,"));
  EXPECT_FALSE(parses("EX01,1,5.00,113.25,2.48,hold_deep,1.90,7,11,1,judge,1.98,2.48,0,"));
  EXPECT_FALSE(parses("EX01,1,5.00,113.25,2.48,hold_deep,1.90,7,0.5120,1,judge,1.98,-20000,0,"));
}

TEST(FuzzRegression, EveryRowTheWriterProducesReadsBackAndFitsAPacket) {
  // The worst row: every column at its limit (the writer clamps beyond), long texts, big numbers.
  mission_log::Record r;
  mission_log::setCompany(r, "ABCDEFGHIJKLMNO");
  mission_log::setPhase(r, "descent_timeout:hold_incomplete:best=29.9s_xx");
  r.profile_id = 65535;
  r.time_s = 1e9f;
  r.pressure_kpa = -1e9f;
  r.depth_m = -1e9f;
  r.sensor_depth_m = 1e9f;
  r.syringe_u = -1e9f;
  r.depth_top_m = -1e9f;
  r.depth_bottom_m = -1e9f;
  r.seq = 4000000000u;
  r.mission = 65535;
  r.kind = mission_log::RecordKind::PreDescent;
  r.utc_ms = UINT64_MAX;
  const std::string row = csvRow(r);
  ASSERT_FALSE(row.empty());
  mission_log::Record back;
  ASSERT_TRUE(mission_log::parseCsvRow(row.data(), row.size(), back)) << row;
  EXPECT_FLOAT_EQ(back.time_s, static_cast<float>(mission_log::kMaxTimeS));
  EXPECT_FLOAT_EQ(back.depth_m, static_cast<float>(-mission_log::kMaxAbsDepthM));
  char json[kReplyTextLen];
  const size_t n = mission_log::formatJson(back, json, sizeof json);
  ASSERT_GT(n, 0u) << "a stored row must always replay";
  EXPECT_NE(std::string(json).find("\"seq\":4000000000"), std::string::npos) << json;
  EXPECT_NE(std::string(json).find("\"time_s\":10000000.00"), std::string::npos) << json;
}

TEST_F(FloatRegression, AnOutOfRangeRowIsReportedOnReplayNotReplayedAsZero) {
  std::string file = mission_log::kCsvHeader;
  file += csvRow(judge(1, 5.0f));
  file += withCrc("EX01,1,1e39,113.25,2.48,hold_deep,1.90,2,0.5120,1,judge,1.98,2.48,0,") + "\r\n";
  file += csvRow(judge(3, 15.0f));
  rig.files.files[config::FLASH_LOG_PATH] = file;
  rig.reboot();
  const size_t from = rig.all.size();
  rig.command("LISTENING");
  rig.run(3000);
  const auto data = since(from, ReplyKind::Data);
  ASSERT_EQ(data.size(), 4u);  // the total, seq 1, seq 3, STOP_DATA
  EXPECT_EQ(data[0].text.rfind(std::string(kDataTotal) + " 2 ", 0), 0u) << "the damaged row is not counted";
  EXPECT_NE(data[1].text.find("\"seq\":1,"), std::string::npos);
  EXPECT_NE(data[2].text.find("\"seq\":3,"), std::string::npos);
  EXPECT_EQ(data[3].text, kStopData);
  EXPECT_TRUE(logged("LISTENING skipped 1 unreadable row(s)", from));
}

// ---- the test doubles ----------------------------------------------------------------------------

TEST(FuzzRegressionFakes, EmptyFramesAndExtremeTargetsAreHandled) {
  test::FakeRadio radio;
  radio.inbox.emplace_back();
  uint8_t buf[8];
  EXPECT_EQ(radio.receive(buf, sizeof buf), 0u);
  EXPECT_TRUE(radio.inbox.empty());

  test::FakeStepper stepper;
  stepper.pos = 100;
  stepper.moveTo(INT32_MIN);  // INT32_MIN - 100 overflowed an i32 distance
  stepper.advance(10);
  EXPECT_EQ(stepper.pos, 90);
  stepper.pos = INT32_MAX - 5;
  stepper.moveTo(INT32_MAX);
  stepper.advance(1000);
  EXPECT_EQ(stepper.pos, INT32_MAX);
  EXPECT_EQ(stepper.physical(), stepper.phys_max);  // the mechanical stop, no wrap-around
}

}  // namespace
}  // namespace fs
