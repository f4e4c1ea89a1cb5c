// HIL mode (issue 17): ESPA's console SIM_ON / SIM_OFF / SIM_GET / SIM_CONFIG run float-sim's plant
// (lib/pool_model) on the board, driven by the stepper's reported position, its pressure in place of
// the Bar02's. On fakes: the real Bar02 stays at surface pressure the whole time (a dry bench).
// Just over 400 lines: 16 cases of the console's four SIM_ commands on one HIL rig.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "config.h"
#include "float_common.h"
#include "hil_pool.h"
#include "led_state.h"
#include "mission_log/record.h"
#include "support/float_rig.h"

namespace fs {
namespace {

using test::FloatRig;

class HilTest : public ::testing::Test {
 protected:
  FloatRig rig;
  void SetUp() override {
    rig.boot();
    rig.console.takeLines();
  }
  void TearDown() override {
    if (!HasFailure()) return;
    for (const auto& l : console_log) std::printf("  console| %s\n", l.c_str());
  }
  // Types a line on ESPA's USB console and returns what it printed within `ms`.
  std::vector<std::string> type(const std::string& line, uint32_t ms = 100) {
    rig.console.input += line + "\r\n";
    rig.run(ms);
    std::vector<std::string> out = rig.console.takeLines();
    console_log.insert(console_log.end(), out.begin(), out.end());
    return out;
  }
  static bool has(const std::vector<std::string>& lines, const std::string& part) {
    for (const auto& l : lines)
      if (l.find(part) != std::string::npos) return true;
    return false;
  }
  static std::string find(const std::vector<std::string>& lines, const std::string& part) {
    for (const auto& l : lines)
      if (l.find(part) != std::string::npos) return l;
    return "";
  }
  // The bottom depth ESPA believes, from its console STATUS line.
  double statusBottomM() {
    const std::string s = find(type("STATUS"), "# ESPA");
    const size_t at = s.find("bottom ");
    EXPECT_NE(at, std::string::npos) << s;
    return at == std::string::npos ? NAN : std::atof(s.c_str() + at + 7);
  }
  // Runs (ticking every 10 ms, as the board's loop would) until the believed bottom depth passes.
  bool runUntilBottom(bool deeper, double m, uint32_t max_ms) {
    for (uint32_t t = 0; t < max_ms; t += 1000) {
      rig.run(1000);
      const double b = statusBottomM();
      if (deeper ? b > m : b < m) return true;
    }
    return false;
  }
  std::string flashLog() const {
    const auto it = rig.files.files.find(config::FLASH_LOG_PATH);
    return it == rig.files.files.end() ? "" : it->second;
  }
  std::vector<std::string> console_log;
};

TEST_F(HilTest, SimOnMarksStatusHeartbeatAndLed) {
  EXPECT_FALSE(has(type("STATUS"), "HIL"));
  const auto on = type("SIM_ON");
  EXPECT_TRUE(has(on, "HIL on: depth is SIMULATED")) << "console";
  EXPECT_TRUE(has(on, "# SIM on (depth SIMULATED)"));
  EXPECT_TRUE(has(type("STATUS"), "| HIL: depth SIMULATED"));
  rig.run(1200);
  const test::Reply* hb = rig.lastHeartbeat();
  ASSERT_NE(hb, nullptr);
  EXPECT_NE(hb->flags & kFlagSimulated, 0) << "the heartbeat carries the HIL flag";
  // The LED's HIL mark: magenta for the first 250 ms of every 2 s, the state's colour otherwise.
  rig.runUntil([&] { return rig.now % espa::kHilMarkPeriodMs == 100; }, 3000, 10);
  EXPECT_EQ(rig.led.r, 255);
  EXPECT_EQ(rig.led.g, 0);
  EXPECT_EQ(rig.led.b, 255);
  rig.runUntil([&] { return rig.now % espa::kHilMarkPeriodMs == 1000; }, 3000, 10);
  EXPECT_FALSE(rig.led.r == 255 && rig.led.g == 0 && rig.led.b == 255);

  EXPECT_TRUE(has(type("SIM_OFF"), "HIL off"));
  EXPECT_FALSE(has(type("STATUS"), "HIL"));
  rig.run(1200);
  EXPECT_EQ(rig.lastHeartbeat()->flags & kFlagSimulated, 0);
}

TEST_F(HilTest, RefusedUnlessTheRealBar02ReadsSurfacePressure) {
  rig.pressure.setTopDepth(0.5);  // the float is actually in the water
  rig.run(200);
  const auto out = type("SIM_ON");
  EXPECT_TRUE(has(out, "ERR refused SIM_ON the real Bar02 reads")) << find(out, "ERR");
  EXPECT_FALSE(has(type("STATUS"), "HIL"));
  rig.pressure.valid = false;
  rig.run(200);
  EXPECT_TRUE(has(type("SIM_ON"), "ERR refused SIM_ON the real Bar02 gives no valid reading"));
  rig.pressure.valid = true;
  rig.pressure.setTopDepth(-0.02);
  rig.run(200);
  EXPECT_TRUE(has(type("SIM_ON"), "HIL on"));
}

TEST_F(HilTest, RefusedWhileAMissionRuns) {
  rig.command("GO");
  rig.run(1500);
  const auto out = type("SIM_ON");
  EXPECT_TRUE(has(out, "ERR refused SIM_ON ESPA is busy (")) << find(out, "ERR");
  EXPECT_FALSE(has(type("STATUS"), "HIL"));
  // and HIL cannot be switched off, nor the pool changed, under a running job
  rig.command("STOP");
  rig.run(500);
  ASSERT_TRUE(has(type("SIM_ON"), "HIL on"));
  rig.command("HOME_MOTOR");
  rig.run(50);
  EXPECT_TRUE(has(type("SIM_OFF", 20), "ERR refused SIM_OFF ESPA is busy"));
  EXPECT_TRUE(has(type("SIM_CONFIG pool_depth_m=3", 20), "ERR refused SIM_CONFIG ESPA is busy"));
}

TEST_F(HilTest, WarnsWhenTheRealBar02SaysTheFloatIsWet) {
  ASSERT_TRUE(has(type("SIM_ON"), "HIL on"));
  rig.pressure.setTopDepth(1.0);  // someone put the float in the pool
  rig.run(500);
  int on_radio = 0;
  for (const auto& r : rig.all)
    on_radio += r.text.find("HIL WARNING: the real Bar02 reads") != std::string::npos;
  EXPECT_EQ(on_radio, 1) << "said once on the radio (then every 10 s)";
  EXPECT_TRUE(has(type("STATUS"), "HIL"));  // the depth source does not switch under a running job
}

TEST_F(HilTest, NeverPersistsAcrossAReboot) {
  ASSERT_TRUE(has(type("SIM_ON"), "HIL on"));
  rig.reboot();
  rig.console.takeLines();
  EXPECT_FALSE(has(type("STATUS"), "HIL"));
  rig.run(1200);
  EXPECT_EQ(rig.lastHeartbeat()->flags & kFlagSimulated, 0);
}

TEST_F(HilTest, SimulatedDepthFollowsThePiston) {
  ASSERT_TRUE(has(type("SIM_ON"), "HIL on"));
  EXPECT_LT(std::fabs(statusBottomM() - config::FLOAT_LENGTH_M), 0.1) << "starts at the surface";
  // Heavy: the simulated float sinks, though the real Bar02 still reads the surface.
  rig.command("SYRINGE_SET 0.9 120");
  ASSERT_TRUE(runUntilBottom(true, 2.0, 120000)) << "never sank";
  EXPECT_LT(std::fabs(rig.pressure.mbar - 1013.25f), 5.0f);
  rig.command("STOP");
  rig.run(200);
  rig.command("HOME_MOTOR");  // homing ends at u = 0: light, it rises
  ASSERT_TRUE(runUntilBottom(false, 1.0, 200000)) << "never rose";
}

TEST_F(HilTest, SimConfigNamedParametersAndClearErrors) {
  auto out = type("SIM_CONFIG neutral_u=0.48 pool_depth_m=3.5");
  ASSERT_TRUE(has(out, "SIM_CONFIG applied")) << find(out, "ERR");
  EXPECT_TRUE(has(out, "neutral_u=0.48"));
  EXPECT_TRUE(has(out, "pool_depth_m=3.5"));
  out = type("SIM_CONFIG depth=3");
  EXPECT_TRUE(has(
      out,
      "ERR bad_line SIM_CONFIG \"depth=3\": unknown key; valid keys: neutral_u [0.05, 0.95], pool_depth_m"))
      << find(out, "ERR");
  out = type("SIM_CONFIG pool_depth_m=40");
  EXPECT_TRUE(has(out, "ERR bad_line SIM_CONFIG pool_depth_m=\"40\" is not a number in [1, 10]"))
      << find(out, "ERR");
  out = type("SIM_CONFIG neutral_u=nan");
  EXPECT_TRUE(has(out, "ERR bad_line SIM_CONFIG neutral_u=\"nan\" is not a number")) << find(out, "ERR");
  out = type("SIM_CONFIG neutral_u=0.4 3");
  EXPECT_TRUE(has(out, "expected key=value")) << find(out, "ERR");
  EXPECT_TRUE(has(type("SIM_CONFIG"), "ERR bad_line SIM_CONFIG needs"));
  EXPECT_TRUE(has(type("SIM_ON now"), "ERR bad_line SIM_ON takes no parameters"));
  // A rejected line changes nothing.
  EXPECT_TRUE(has(type("SIM_GET"), "pool_depth_m=3.5"));
}

TEST_F(HilTest, ReferencePositionalFormMapsOntoTheModel) {
  const auto out = type("SIM_CONFIG 0.35 0.05 1.5 3.0");
  ASSERT_TRUE(has(out, "SIM_CONFIG applied")) << find(out, "ERR");
  // SIM_GET shows the reference's terms recomputed from our model: the mapping round-trips.
  const std::string ref = find(out, "reference:");
  EXPECT_NE(ref.find("uNeutral=0.350 accelGain=0.0500 dragQuad=1.500 poolDepth=3.00"), std::string::npos)
      << ref;
  EXPECT_TRUE(has(out, "neutral_u=0.35"));
  EXPECT_TRUE(has(out, "pool_depth_m=3 "));
  EXPECT_TRUE(has(type("SIM_CONFIG 0.35 0.05 1.5"), "takes 4 positionals"));
  EXPECT_TRUE(has(type("SIM_CONFIG 0.35 9 1.5 3"),
                  "ERR bad_line SIM_CONFIG accelGain=\"9\" is not a number in [0.005, 0.5]"));
}

TEST_F(HilTest, ReferenceNeutralIsNeutralInThePlant) {
  espa::HilPool pool;
  espa::HilConfig cfg;
  char err[600];
  ASSERT_TRUE(pool.parseConfig("0.35 0.05 1.5 3.0", cfg, err, sizeof err)) << err;
  pool.configure(cfg);
  EXPECT_NEAR(pool.plant().neutralU(espa::HilPool::kNeutralRefDepthM), 0.35, 1e-3);
  EXPECT_NEAR(pool.accelGain(), 0.05, 1e-4);
  EXPECT_NEAR(pool.dragQuad(), 1.5, 1e-3);
}

TEST_F(HilTest, RadioHeldOffWhileTheSimulatedAntennaIsUnderWater) {
  ASSERT_TRUE(has(type("SIM_CONFIG radio_off_under_water=1"), "SIM_CONFIG applied"));
  ASSERT_TRUE(has(type("SIM_ON"), "HIL on"));
  rig.command("SYRINGE_SET 0.95 200");
  ASSERT_TRUE(runUntilBottom(true, 1.5, 120000));
  const size_t sent = rig.radio.sent.size();
  rig.run(5000);
  EXPECT_EQ(rig.radio.sent.size(), sent) << "no frame reaches the air while submerged";
  EXPECT_TRUE(has(type("SIM_GET"), "(radio held off)"));
  // Nor does a command from the station arrive: it is lost in the water, never executed.
  rig.command("STOP");
  rig.run(2000);
  EXPECT_TRUE(has(type("STATUS"), "executing SYRINGE_SET"));
  // The console still works: STOP and HOME_MOTOR there (homing ends at u = 0: the float rises).
  type("STOP");
  type("HOME_MOTOR");
  const bool back = rig.runUntil([&] { return rig.radio.sent.size() > sent; }, 200000, 10);
  EXPECT_TRUE(back) << "the radio is back once the antenna is out";
  EXPECT_FALSE(has(type("SIM_GET"), "(radio held off)"));
}

TEST_F(HilTest, EveryLogRowOfAHilMissionIsMarked) {
  ASSERT_TRUE(has(type("SIM_ON"), "HIL on"));
  rig.command("GO");
  ASSERT_TRUE(rig.runUntil(
      [&] {
        const test::Reply* hb = rig.lastHeartbeat();
        return hb != nullptr && hb->text == kFloatIdleWithData;
      },
      1500000, 10))
      << "the HIL mission did not finish";
  if (std::getenv("HIL_DEBUG"))
    for (const auto& r : rig.all) std::printf("%u %s\n", static_cast<unsigned>(r.kind), r.text.c_str());
  const std::string log = flashLog();
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.rfind(mission_log::kCsvHeader, 0), 0u);
  size_t rows = 0, marked = 0, at = std::strlen(mission_log::kCsvHeader);
  while (at < log.size()) {
    const size_t end = log.find("\r\n", at);
    mission_log::Record r;
    ASSERT_TRUE(mission_log::parseCsvRow(log.c_str() + at, end - at, r)) << log.substr(at, end - at);
    ++rows;
    marked += r.hil ? 1 : 0;
    at = end + 2;
  }
  EXPECT_GT(rows, 10u);
  EXPECT_EQ(marked, rows) << "every row of a HIL mission says its depth is simulated";
  // The replay packets carry it to the station.
  rig.command("LISTENING");
  ASSERT_TRUE(rig.runUntil([&] { return rig.sawText(kStopData); }, 120000));
  int packets = 0, hil_packets = 0;
  for (const auto& r : rig.all) {
    if (r.kind != ReplyKind::Data || r.text.rfind("{\"company_number\"", 0) != 0) continue;
    ++packets;
    hil_packets += r.text.find(",\"hil\":1}") != std::string::npos ? 1 : 0;
    EXPECT_NE(r.flags & kFlagSimulated, 0);
  }
  EXPECT_GT(packets, 0);
  EXPECT_EQ(hil_packets, packets);
}

TEST_F(HilTest, RowsWrittenWithoutHilAreNotMarked) {
  rig.command("GO");
  rig.run(3000);
  rig.command("STOP");
  rig.run(500);
  const std::string log = flashLog();
  ASSERT_FALSE(log.empty());
  const size_t at = std::strlen(mission_log::kCsvHeader);
  const size_t end = log.find("\r\n", at);
  mission_log::Record r;
  ASSERT_TRUE(mission_log::parseCsvRow(log.c_str() + at, end - at, r));
  EXPECT_FALSE(r.hil);
  char json[kReplyTextLen];
  ASSERT_GT(mission_log::formatJson(r, json, sizeof json), 0u);
  EXPECT_EQ(std::string(json).find("hil"), std::string::npos);
}

TEST_F(HilTest, DumpLogPrintsTheFlashLogAsTheExportsCsv) {
  rig.command("COMPANY_SET -X1");  // a company a spreadsheet would take for a formula
  rig.run(500);
  rig.command("GO");
  rig.run(20000);
  EXPECT_TRUE(has(type("DUMP_LOG"), "ERR refused DUMP_LOG ESPA is busy (GO)"));
  rig.command("STOP");
  rig.run(500);
  const uint32_t rows = [&] {
    uint32_t n = 0;
    const std::string log = flashLog();
    for (size_t at = log.find("\r\n"); at != std::string::npos; at = log.find("\r\n", at + 2)) ++n;
    return n - 1;  // the header
  }();
  ASSERT_GT(rows, 5u);
  const auto out = type("DUMP_LOG", 20000);
  size_t first = 0;
  while (first < out.size() && out[first].rfind("# DUMP_LOG: the flash log as CSV", 0) != 0) ++first;
  ASSERT_LT(first, out.size());
  std::vector<std::string> csv;
  for (size_t i = first + 1; i < out.size() && out[i].rfind("# DUMP_LOG done", 0) != 0; ++i)
    if (out[i].rfind("#", 0) != 0) csv.push_back(out[i]);
  ASSERT_FALSE(csv.empty());
  // The export's columns: the spec's seven (the flash header's first seven), then the packets' keys.
  EXPECT_EQ(csv[0].rfind("company_number,profile_id,time_s,pressure_kpa,depth_m,phase,sensor_depth_m,", 0),
            0u)
      << csv[0];
  EXPECT_NE(csv[0].find(",kind,"), std::string::npos);
  EXPECT_EQ(csv[0].find(",crc"), std::string::npos) << "the flash's own CRC is not an export column";
  EXPECT_EQ(csv.size() - 1, rows) << "every readable row, samples included";
  for (size_t i = 1; i < csv.size(); ++i)
    EXPECT_EQ(csv[i].rfind("'-X1,", 0), 0u) << "formula-safe: " << csv[i];
  EXPECT_TRUE(has(out, "# DUMP_LOG done: " + std::to_string(rows) + " rows"));
}

TEST_F(HilTest, StopAbortsADump) {
  rig.command("GO");
  rig.run(20000);
  rig.command("STOP");
  rig.run(500);
  const auto started = type("DUMP_LOG", 30);
  ASSERT_TRUE(has(started, "# DUMP_LOG: the flash log as CSV"));
  rig.console.input += "STOP\r\n";
  rig.run(2000);
  const auto rest = rig.console.takeLines();
  EXPECT_TRUE(has(rest, "# DUMP_LOG aborted"));
  EXPECT_FALSE(has(rest, "# DUMP_LOG done"));
}

TEST(HilConfigParse, HostileArgumentsAreRejectedAndChangeNothing) {
  espa::HilPool pool;
  const std::string long_token(300, '9');
  std::string many;
  for (int i = 0; i < 40; ++i) many += " neutral_u=0.4";
  const char* bad[] = {"=",
                       "=0.4",
                       "neutral_u=",
                       "neutral_u==0.4",
                       "neutral_u=0.4x",
                       "neutral_u=inf",
                       "neutral_u=-nan",
                       "neutral_u=1e40",
                       "pool_depth_m=0x4",
                       "NEUTRAL_U=0.4",
                       "neutral_u 0.4",
                       "0.35 0.05 1.5 nan",
                       "0.35 0.05 1.5 3 4",
                       "0.35 0.05 1.5 ice=1",
                       "\t",
                       long_token.c_str(),
                       many.c_str()};
  for (const char* args : bad) {
    espa::HilConfig cfg;
    cfg.pool_depth_m = 7.0f;
    char err[600] = "";
    EXPECT_FALSE(pool.parseConfig(args, cfg, err, sizeof err)) << "accepted: " << args;
    EXPECT_EQ(cfg.pool_depth_m, 7.0f) << args;
    EXPECT_NE(std::string(err).find(" ["), std::string::npos)
        << "says what is valid: " << args << ": " << err;
    EXPECT_LT(std::strlen(err), sizeof err - 1) << "the reason fits: " << args;
  }
  espa::HilConfig cfg;
  char err[600];
  ASSERT_TRUE(pool.parseConfig(" \tneutral_u=0.4\t ice=0 ", cfg, err, sizeof err)) << err;
  EXPECT_FLOAT_EQ(cfg.neutral_u, 0.4f);
  EXPECT_FLOAT_EQ(cfg.ice, 0.0f);
}

TEST(HilRecord, LegacyRowsWithoutTheHilOrCurrentColumnStillParse) {
  mission_log::Record r;
  mission_log::setCompany(r, "PN01");
  r.seq = 7;
  r.hil = true;
  r.current_ma = 243.0f;
  char row[mission_log::kMaxRowLen + 8];
  const size_t n = mission_log::formatCsvRow(r, row, sizeof row);
  ASSERT_GT(n, 0u);
  mission_log::Record back;
  ASSERT_TRUE(mission_log::parseCsvRow(row, n, back));
  EXPECT_TRUE(back.hil);
  EXPECT_FLOAT_EQ(back.current_ma, 243.0f);
  auto resealed = [](std::string text) {  // a row without its crc, sealed with its own
    char crc[8];
    std::snprintf(crc, sizeof crc, "%04X", mission_log::crc16(text.data(), text.size()));
    return text + crc;
  };
  // The previous release's row: no current_ma column.
  std::string body(row, n - 2);
  body.erase(body.size() - 4);  // crc
  ASSERT_EQ(body.substr(body.size() - 7), ",1,243,");
  body.erase(body.size() - 4);  // "243,"
  const std::string previous = resealed(body);
  ASSERT_TRUE(mission_log::parseCsvRow(previous.data(), previous.size(), back)) << previous;
  EXPECT_TRUE(back.hil);
  EXPECT_FLOAT_EQ(back.current_ma, 0.0f) << "no reading in that row";
  // Older still: no hil column either.
  body.erase(body.size() - 2);  // "1,"
  const std::string legacy = resealed(body);
  ASSERT_TRUE(mission_log::parseCsvRow(legacy.data(), legacy.size(), back)) << legacy;
  EXPECT_FALSE(back.hil);
  EXPECT_EQ(back.seq, 7u);
  // A hil column that is neither 0 nor 1 is damage; so is a current that is not a number.
  std::string sealed(row, n - 6);  // without crc and line ending: "...,1,243,"
  std::string bad_hil = sealed;
  bad_hil.replace(bad_hil.size() - 6, 1, "7");
  const std::string bad = resealed(bad_hil);
  EXPECT_FALSE(mission_log::parseCsvRow(bad.data(), bad.size(), back)) << bad;
  std::string bad_current = sealed;
  bad_current.replace(bad_current.size() - 4, 3, "2x3");
  const std::string not_number = resealed(bad_current);
  EXPECT_FALSE(mission_log::parseCsvRow(not_number.data(), not_number.size(), back)) << not_number;
}

}  // namespace
}  // namespace fs
