// The protocol contract: command table lookups, frame decoding, ESPB's line parser (every row of
// the table, accepted and rejected forms), the STATUS line and the protocol JSON.
// Just over 400 lines: a case for every row of the table and every accepted and rejected form of
// ESPB's line, which read best as one list beside each other.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "float_common.h"
#include "protocol/command_line.h"
#include "protocol/error_line.h"
#include "protocol/frames.h"
#include "protocol/line_assembler.h"
#include "protocol/params.h"
#include "protocol/protocol_json.h"
#include "protocol/status_line.h"

namespace fs {
namespace {

using protocol::LineKind;
using protocol::parseCommandLine;

protocol::ParsedLine parse(const std::string& s) {
  return parseCommandLine(s.data(), s.size());
}

struct SeedRow {
  const char* name;
  int number;
  const char* ack;
  int params;
};

// The seed's command table, restated here so a change to kCommands has to be deliberate.
constexpr SeedRow kSeed[] = {
    {"GO", 1, "GO_RECVD", 0},
    {"LISTENING", 2, "DATA_OR_STOP_DATA", 0},
    {"BALANCE", 3, "CMD3_RECVD", 0},
    {"CLEAR_SD", 4, "CMD4_RECVD", 0},
    {"SWITCH_AUTO_MODE", 5, "SWITCH_AM_RECVD", 0},
    {"SEND_PACKAGE", 6, "JSON_LIVE_PACKET", 0},
    {"TRY_UPLOAD", 7, "TRY_UPLOAD_RECVD", 0},
    {"PARAMS", 8, "CHNG_PARMS_RECVD", 3},
    {"TEST_FREQ", 9, "TEST_FREQ_RECVD", 1},
    {"TEST_STEPS", 10, "TEST_STEPS_RECVD", 1},
    {"DEBUG", 11, "DEBUG_MODE_RECVD", 0},
    {"HOME_MOTOR", 12, "HOME_RECVD", 0},
    {"STOP", 13, "STOP_RECVD", 0},
    {"PARAMS_EXT", 14, "CHNG_PID_EXT_RECVD", 2},
    {"SYRINGE_SET", 15, "SYRINGE_SET_RECVD", 2},
    {"PID_HOLD", 16, "PID_HOLD_RECVD", 2},
    {"PID_STEP", 17, "PID_STEP_RECVD", 1},
    {"SURFACE_OFFSET", 18, "SURFACE_OFF_RECVD", 1},
};

TEST(CommandTable, SeedRowsAreExactAndExtensionsAreAppended) {
  ASSERT_GE(kCommandCount, 18u);
  for (size_t i = 0; i < 18; ++i) {
    const SeedRow& row = kSeed[i];
    const CommandSpec& spec = kCommands[i];
    EXPECT_STREQ(spec.name, row.name);
    EXPECT_EQ(static_cast<int>(spec.number), row.number);
    EXPECT_STREQ(spec.ack, row.ack);
    EXPECT_EQ(spec.param_count, row.params);
  }
  for (size_t i = 18; i < kCommandCount; ++i) {
    EXPECT_EQ(static_cast<int>(kCommands[i].number), static_cast<int>(i) + 1) << kCommands[i].name;
  }
}

TEST(CommandTable, FindsByNameAndNumberBothWays) {
  for (const CommandSpec& spec : kCommands) {
    EXPECT_EQ(findCommand(spec.name, std::strlen(spec.name)), &spec);
    EXPECT_EQ(findCommand(spec.number), &spec);
  }
  EXPECT_EQ(findCommand("go", 2), nullptr);
  EXPECT_EQ(findCommand("GOX", 3), nullptr);
  EXPECT_EQ(findCommand("G", 1), nullptr);
  EXPECT_EQ(findCommand(Cmd::Probe), nullptr);
  EXPECT_EQ(findCommand(static_cast<Cmd>(200)), nullptr);
}

TEST(CommandTable, ParameterSlotsOfOneCommandNeverOverlap) {
  for (const CommandSpec& spec : kCommands) {
    std::string used(sizeof(CommandFrame::payload), '.');
    for (uint8_t i = 0; i < spec.param_count; ++i) {
      const ParamSpec& p = spec.params[i];
      size_t size = 0;
      switch (p.kind) {
        case ParamKind::F32:
        case ParamKind::I32:
          size = 4;
          break;
        case ParamKind::U16:
          size = 2;
          break;
        case ParamKind::U64:
          size = 8;
          break;
        case ParamKind::Text:
          size = 16;  // 15 characters + NUL per text slot
          break;
      }
      for (size_t b = p.slot * size; b < (p.slot + 1) * size; ++b) {
        ASSERT_LT(b, used.size()) << spec.name;
        EXPECT_EQ(used[b], '.') << spec.name << " " << p.name;
        used[b] = 'x';
      }
    }
  }
}

TEST(Frames, DecodeChecksExactLengthAndVersion) {
  CommandFrame f = protocol::makeProbe();
  f.command = 1;
  f.seq = 7;
  const uint8_t* bytes = reinterpret_cast<const uint8_t*>(&f);
  CommandFrame out{};
  EXPECT_TRUE(decodeCommandFrame(bytes, sizeof f, out));
  EXPECT_EQ(out.seq, 7);
  EXPECT_FALSE(decodeCommandFrame(bytes, sizeof f - 1, out));
  EXPECT_FALSE(decodeCommandFrame(bytes, 20, out));  // the reference's v10 frame size
  CommandFrame bad = f;
  bad.version = 2;
  EXPECT_FALSE(decodeCommandFrame(reinterpret_cast<const uint8_t*>(&bad), sizeof bad, out));

  ReplyFrame r = protocol::makeReply(ReplyKind::Ack, 7, 12450, kFlagAutoMode, "GO_RECVD");
  ReplyFrame rout{};
  EXPECT_TRUE(decodeReplyFrame(reinterpret_cast<const uint8_t*>(&r), sizeof r, rout));
  EXPECT_STREQ(rout.text, "GO_RECVD");
  EXPECT_EQ(rout.battery_mv, 12450);
  EXPECT_FALSE(decodeReplyFrame(reinterpret_cast<const uint8_t*>(&r), 250, rout));  // reference size
  r.kind = 9;
  EXPECT_FALSE(decodeReplyFrame(reinterpret_cast<const uint8_t*>(&r), sizeof r, rout));
}

TEST(Frames, ReplyTextIsAlwaysTerminated) {
  std::string longText(400, 'a');
  ReplyFrame r = protocol::makeReply(ReplyKind::Log, 0, 0, 0, longText.c_str());
  EXPECT_EQ(std::strlen(r.text), kReplyTextLen - 1);
  std::memset(r.text, 'b', sizeof r.text);  // a sender that forgot the NUL
  ReplyFrame out{};
  ASSERT_TRUE(decodeReplyFrame(reinterpret_cast<const uint8_t*>(&r), sizeof r, out));
  EXPECT_EQ(std::strlen(out.text), kReplyTextLen - 1);
}

// ---- parser: accepted forms ----

// A valid sample line for each command (values inside ESPA's ranges).
std::string sampleLine(const CommandSpec& spec) {
  std::string line = spec.name;
  for (uint8_t i = 0; i < spec.param_count; ++i) {
    const ParamSpec& p = spec.params[i];
    line += ' ';
    switch (p.kind) {
      case ParamKind::Text:
        line += "EX07";
        break;
      case ParamKind::U64:
        line += "1765660000123";
        break;
      default: {
        char buf[32];
        protocol::formatNumber(p.min, buf, sizeof buf);
        line += buf;
      }
    }
  }
  return line;
}

TEST(Parser, AcceptsEveryCommandWithItsParameters) {
  for (const CommandSpec& spec : kCommands) {
    const std::string line = sampleLine(spec);
    const auto r = parse(line);
    ASSERT_EQ(r.kind, LineKind::Command) << line << ": " << r.error;
    EXPECT_EQ(r.spec, &spec);
    EXPECT_EQ(r.frame.version, kProtocolVersion);
    EXPECT_EQ(r.frame.command, static_cast<uint8_t>(spec.number));
    EXPECT_EQ(r.frame.seq, 0);
    char err[128];
    EXPECT_TRUE(protocol::checkParamRanges(r.frame, spec, err, sizeof err)) << line << ": " << err;
  }
}

TEST(Parser, RejectsMissingAndExtraTokensForEveryCommand) {
  for (const CommandSpec& spec : kCommands) {
    const std::string extra = sampleLine(spec) + " 1";
    const auto r = parse(extra);
    EXPECT_EQ(r.kind, LineKind::Error) << extra;
    ASSERT_NE(r.subject, nullptr) << extra;
    EXPECT_STREQ(r.subject, spec.name) << r.error;  // the error line names the command it is about
    if (spec.param_count > 0) {
      const auto m = parse(spec.name);
      EXPECT_EQ(m.kind, LineKind::Error) << spec.name;
      EXPECT_NE(std::string(m.error).find("needs"), std::string::npos) << m.error;
    }
  }
}

TEST(Parser, CarriesValuesIntoTheirSlots) {
  auto r = parse("PARAMS 0.5 0.1 3");
  ASSERT_EQ(r.kind, LineKind::Command);
  EXPECT_FLOAT_EQ(protocol::paramValue(r.frame, r.spec->params[0]), 0.5f);
  EXPECT_FLOAT_EQ(protocol::paramValue(r.frame, r.spec->params[1]), 0.1f);
  EXPECT_FLOAT_EQ(protocol::paramValue(r.frame, r.spec->params[2]), 3.0f);

  r = parse("TEST_FREQ 65535");
  ASSERT_EQ(r.kind, LineKind::Command);
  EXPECT_EQ(protocol::paramValue(r.frame, r.spec->params[0]), 65535);

  r = parse("TEST_STEPS -2147483648");
  ASSERT_EQ(r.kind, LineKind::Command);
  EXPECT_EQ(protocol::paramValue(r.frame, r.spec->params[0]), -2147483648.0);

  r = parse("TIME_SYNC 1765660000123");
  ASSERT_EQ(r.kind, LineKind::Command);
  uint64_t ms = 0;
  std::memcpy(&ms, &r.frame.payload, sizeof ms);
  EXPECT_EQ(ms, 1765660000123ull);

  r = parse("COMPANY_SET EX12");
  ASSERT_EQ(r.kind, LineKind::Command);
  char text[16];
  protocol::paramText(r.frame, r.spec->params[0], text, sizeof text);
  EXPECT_STREQ(text, "EX12");

  r = parse("PROFILE_SET 2 2.5 0.4 0.33 30 180 120");
  ASSERT_EQ(r.kind, LineKind::Command);
  EXPECT_EQ(protocol::paramValue(r.frame, r.spec->params[0]), 2);
  EXPECT_FLOAT_EQ(protocol::paramValue(r.frame, r.spec->params[6]), 120.0f);
}

TEST(Parser, TrimsAndSplitsOnAnyWhitespaceRun) {
  auto r = parse("  \tSYRINGE_SET   0.5\t 10  \r");
  ASSERT_EQ(r.kind, LineKind::Command) << r.error;
  EXPECT_FLOAT_EQ(protocol::paramValue(r.frame, r.spec->params[1]), 10.0f);
  EXPECT_EQ(parse("").kind, LineKind::Empty);
  EXPECT_EQ(parse("   \t ").kind, LineKind::Empty);
}

TEST(Parser, StatusTakesNoTokens) {
  EXPECT_EQ(parse("STATUS").kind, LineKind::Status);
  EXPECT_EQ(parse(" STATUS ").kind, LineKind::Status);
  const auto r = parse("STATUS now");
  EXPECT_EQ(r.kind, LineKind::Error);
  EXPECT_STREQ(r.subject, "STATUS");
  EXPECT_STREQ(r.error, "takes no parameters");
}

TEST(Parser, UnknownCommandListsTheValidOnes) {
  const auto r = parse("FOO");
  ASSERT_EQ(r.kind, LineKind::Error);
  const std::string e = r.error;
  EXPECT_EQ(e.rfind("unknown command \"FOO\" (valid: GO, LISTENING, ", 0), 0u) << e;
  EXPECT_EQ(r.subject, nullptr);  // about no command of the table
  for (const CommandSpec& spec : kCommands) EXPECT_NE(e.find(spec.name), std::string::npos) << spec.name;
  EXPECT_NE(e.find("STATUS)"), std::string::npos);
  EXPECT_EQ(parse("go").kind, LineKind::Error);  // case-sensitive like the seed
}

TEST(Parser, ParameterCountErrorNamesTheParameters) {
  EXPECT_STREQ(parse("TEST_FREQ").error, "needs 1 parameter: freq (u16 0..65535)");
  EXPECT_STREQ(parse("TEST_FREQ").subject, "TEST_FREQ");
  EXPECT_STREQ(parse("PARAMS 1 2").error,
               "needs 3 parameters: kp (f32 0..100) ki (f32 0..100) kd (f32 0..100)");
  EXPECT_STREQ(parse("GO now").error, "takes no parameters");
}

TEST(Parser, NumbersMustBeWholeFiniteAndInTheirTypeRange) {
  const char* rejected[] = {
      "TEST_FREQ 65536",
      "TEST_FREQ -1",
      "TEST_FREQ 12.5",
      "TEST_FREQ 1e3",
      "TEST_FREQ 0x10",
      "TEST_FREQ abc",
      "TEST_STEPS 2147483648",
      "TEST_STEPS -2147483649",
      "TEST_STEPS 1.0",
      "TEST_STEPS 5x",
      "PARAMS 1 2 nan",
      "PARAMS 1 2 inf",
      "PARAMS 1 2 1e39",
      "PARAMS 1 2 3,",
      "PARAMS 1 2 0x1p3",
      "PARAMS 1 2 .",
      "PARAMS 1 2 -",
      "SURFACE_OFFSET 1..2",
      "TIME_SYNC -5",
      "TIME_SYNC 1.5e12",
      "TIME_SYNC 99999999999999999999",
      "COMPANY_SET E,X",
      "COMPANY_SET ABCDEFGHIJKLMNOP",
  };
  for (const char* line : rejected) {
    const auto r = parse(line);
    EXPECT_EQ(r.kind, LineKind::Error) << line;
    EXPECT_NE(r.error[0], '\0') << line;
  }
  EXPECT_STREQ(parse("TEST_FREQ 70000").error, "freq: \"70000\" is not a u16 (0..65535)");
  EXPECT_STREQ(parse("PARAMS 1 2 nan").error, "kd: \"nan\" is not a finite number (f32)");
  EXPECT_STREQ(parse("PARAMS 1 2 nan").subject, "PARAMS");
  // Out of the table's range but well-typed: ESPB forwards it, ESPA rejects it.
  EXPECT_EQ(parse("SYRINGE_SET 1.5 10").kind, LineKind::Command);
  EXPECT_EQ(parse("PARAMS -1 +2 3.").kind, LineKind::Command);
}

TEST(Parser, RejectsLinesLongerThan95Characters) {
  std::string ok = "GO" + std::string(93, ' ');
  EXPECT_EQ(parse(ok).kind, LineKind::Command);
  const auto r = parse(ok + " ");
  EXPECT_EQ(r.kind, LineKind::Error);
  EXPECT_STREQ(r.error, "line too long (96 characters, max 95)");
  EXPECT_EQ(r.subject, nullptr);
}

TEST(Params, RangeCheckNamesValueAndBounds) {
  auto r = parse("SYRINGE_SET 1.5 10");
  char err[128];
  EXPECT_FALSE(protocol::checkParamRanges(r.frame, *r.spec, err, sizeof err));
  EXPECT_STREQ(err, "u=1.5 outside [0, 1]");
  r = parse("SYRINGE_SET 1 10");
  EXPECT_TRUE(protocol::checkParamRanges(r.frame, *r.spec, err, sizeof err));
  r = parse("PARAMS_EXT 10 0.1");
  EXPECT_FALSE(protocol::checkParamRanges(r.frame, *r.spec, err, sizeof err));
  EXPECT_STREQ(err, "period_ms=10 outside [20, 500]");
  r = parse("PARAMS_EXT 20 0.05");  // bounds are inclusive, compared as floats
  EXPECT_TRUE(protocol::checkParamRanges(r.frame, *r.spec, err, sizeof err)) << err;
  r = parse("PID_HOLD 2.5 0.1");
  EXPECT_FALSE(protocol::checkParamRanges(r.frame, *r.spec, err, sizeof err));
  EXPECT_STREQ(err, "dur_s=0.1 outside [1, 600]");
}

// ---- error lines ----

TEST(ErrorLine, ResultSubjectThenDetail) {
  char line[128];
  protocol::formatErrorLine(ErrResult::Refused, "SYRINGE_SET", "u=1.5 outside [0, 1]", line, sizeof line);
  EXPECT_STREQ(line, "ERR refused SYRINGE_SET u=1.5 outside [0, 1]");
  protocol::formatErrorLine(ErrResult::BadLine, nullptr, "line too long", line, sizeof line);
  EXPECT_STREQ(line, "ERR bad_line - line too long");
  protocol::formatErrorLine(ErrResult::BridgeBusy, "STATUS", "a\nb", line, sizeof line);
  EXPECT_STREQ(line, "ERR bridge_busy STATUS a?b");  // always one line
  protocol::formatErrorLine(ErrResult::NotDelivered, "GO", "not delivered to the float", line, 12);
  EXPECT_STREQ(line, "ERR not_del");  // cut, never overrun
}

TEST(ErrorLine, OnlyTheGrammarPassesAsAFloatError) {
  char why[64];
  EXPECT_TRUE(protocol::checkErrorText("refused GO the syringe is not homed", why, sizeof why));
  EXPECT_TRUE(protocol::checkErrorText("bad_line - unknown command number 99", why, sizeof why));
  EXPECT_TRUE(protocol::checkErrorText("refused STATUS x", why, sizeof why));
  EXPECT_FALSE(protocol::checkErrorText("SYRINGE_SET u=1.5 outside [0, 1]", why, sizeof why));
  EXPECT_STREQ(why, "unknown result");
  EXPECT_FALSE(protocol::checkErrorText("refused FOO x", why, sizeof why));
  EXPECT_FALSE(protocol::checkErrorText("refused", why, sizeof why));
  EXPECT_FALSE(protocol::checkErrorText("refused GO a\x01b", why, sizeof why));
}

// ---- STATUS line ----

TEST(StatusLine, BootLineAndEveryState) {
  char line[128];
  protocol::BridgeStatus s;
  protocol::formatStatusLine(s, line, sizeof line);
  EXPECT_EQ(std::string(line), "UNKNOWN | AUTO_MODE_NO | CONN_LOST | BATTERY: 0 | RSSI: 0" +
                                   std::string(status::kContractSuffix) + kContractHash);
  s.state_number = 1;
  s.auto_mode = false;
  s.conn_ok = true;
  s.battery_mv = 12450;
  s.rssi_dbm = -63;
  protocol::formatStatusLine(s, line, sizeof line);
  EXPECT_EQ(std::string(line), "CONNECTED_W_DATA | AUTO_MODE_NO | CONN_OK | BATTERY: 12450 | RSSI: -63" +
                                   std::string(status::kContractSuffix) + kContractHash);
  s.state_number = 0;
  s.auto_mode = true;
  protocol::formatStatusLine(s, line, sizeof line);
  EXPECT_EQ(std::string(line), "CONNECTED | AUTO_MODE_YES | CONN_OK | BATTERY: 12450 | RSSI: -63" +
                                   std::string(status::kContractSuffix) + kContractHash);
  s.state_number = 2;
  s.battery_mv = 65535;
  protocol::formatStatusLine(s, line, sizeof line);
  EXPECT_EQ(std::string(line), "EXECUTING_CMD | AUTO_MODE_YES | CONN_OK | BATTERY: 65535 | RSSI: -63" +
                                   std::string(status::kContractSuffix) + kContractHash);
  s.state_number = 7;
  protocol::formatStatusLine(s, line, sizeof line);
  EXPECT_EQ(std::string(line).rfind("STATUS_ERROR | ", 0), 0u);
}

// The contract hashes close every line: ESPB's own always, the float's behind a slash once known;
// the widest line (every suffix, the widest numbers) fits ESPB's buffer whole.
TEST(StatusLine, EndsWithTheContractsAndTheWidestLineFits) {
  protocol::BridgeStatus s;
  s.state_number = 2;
  s.auto_mode = true;
  s.conn_ok = true;
  s.battery_mv = 65535;
  s.rssi_dbm = -128;
  s.hil = true;
  s.has_cfg = true;
  s.cfg = 0xdeadbeef;
  s.has_current = true;
  s.current_ma = -999999;
  s.has_float_contract = true;
  s.float_contract = 0x0badf00d;
  char line[protocol::kStatusLineMax];
  const size_t n = protocol::formatStatusLine(s, line, sizeof line);
  const std::string want =
      std::string("EXECUTING_CMD | AUTO_MODE_YES | CONN_OK | BATTERY: 65535 | RSSI: -128 | HIL") +
      " | CFG deadbeef | CURRENT: -999999" + status::kContractSuffix + kContractHash + "/0badf00d";
  EXPECT_EQ(std::string(line), want);
  EXPECT_EQ(n, want.size());
  EXPECT_LT(n + 1, sizeof line);
}

TEST(LineAssembler, SplitsOnCrOrLfAndFlagsOverflow) {
  protocol::LineAssembler a;
  std::string got;
  for (char c : std::string("GO\r\nSTATUS\n")) {
    if (a.push(c)) got += "[" + std::string(a.line(), a.length()) + "]";
  }
  EXPECT_EQ(got, "[GO][][STATUS]");
  for (int i = 0; i < 300; ++i) a.push('x');
  ASSERT_TRUE(a.push('\n'));
  EXPECT_TRUE(a.overflowed());
  EXPECT_EQ(a.length(), 300u);
  EXPECT_EQ(parseCommandLine(a.line(), a.length()).kind, LineKind::Error);
}

TEST(ProtocolJson, ListsEveryCommandWithParamsAndTheFixedStrings) {
  const std::string j = protocol::protocolJson();
  EXPECT_EQ(j.rfind("{\"protocol_version\":1,\"commands\":[", 0), 0u);
  for (const CommandSpec& spec : kCommands) {
    EXPECT_NE(j.find("{\"name\":\"" + std::string(spec.name) + "\",\"number\":" +
                     std::to_string(static_cast<int>(spec.number)) + ",\"ack\":\"" + spec.ack + "\""),
              std::string::npos)
        << spec.name;
  }
  EXPECT_NE(j.find("{\"name\":\"u\",\"kind\":\"f32\",\"min\":0,\"max\":1,\"unit\":\"\",\"choices\":[]}"),
            std::string::npos);
  EXPECT_NE(j.find("\"unit\":\"\",\"choices\":[\"cascade\",\"pid\"]}"), std::string::npos);
  EXPECT_NE(
      j.find("{\"name\":\"n\",\"kind\":\"i32\",\"min\":-2147483648,\"max\":2147483647,\"unit\":\"steps\","
             "\"choices\":[]}"),
      std::string::npos);
  EXPECT_NE(j.find("\"alpha_d\",\"kind\":\"f32\",\"min\":0.05,"), std::string::npos);
  EXPECT_NE(j.find("\"idle\":[\"FLOAT_IDLE\",\"FLOAT_IDLE_W_DATA\"],\"stop_data\":\"STOP_DATA\""),
            std::string::npos);
  EXPECT_NE(
      j.find("\"status_states\":{\"UNKNOWN\":-1,\"CONNECTED\":0,\"CONNECTED_W_DATA\":1,\"EXECUTING_CMD\":2"),
      std::string::npos);
  EXPECT_NE(j.find("\"stop_data\":\"STOP_DATA\",\"data_total\":\"DATA_TOTAL\""), std::string::npos);
  EXPECT_NE(j.find("\"effect\":\"Clear the flash CSV log and the legacy buffer\",\"group\":\"Maintenance\","
                   "\"confirm\":\"Erase"),
            std::string::npos);
  EXPECT_EQ(j.back(), '}');
}

TEST(CommandTable, EveryCommandHasAPanelGroupAndOnlyTheRiskyOnesAskForConfirmation) {
  const std::string groups[] = {"Mission", "Tuning", "Bench", "Maintenance"};
  std::vector<std::string> confirmed;
  for (const CommandSpec& spec : kCommands) {
    ASSERT_NE(spec.group, nullptr) << spec.name;
    EXPECT_NE(std::find(std::begin(groups), std::end(groups), std::string(spec.group)), std::end(groups))
        << spec.name << " in unknown group " << spec.group;
    ASSERT_NE(spec.confirm, nullptr) << spec.name;
    if (spec.confirm[0] != '\0') confirmed.emplace_back(spec.name);
  }
  EXPECT_EQ(confirmed, (std::vector<std::string>{"GO", "BALANCE", "CLEAR_SD", "TRY_UPLOAD", "CONFIG_RESET"}));
}

}  // namespace
}  // namespace fs
