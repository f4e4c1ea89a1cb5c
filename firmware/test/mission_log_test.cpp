// The flash mission log: CSV rows with the spec's columns, CRC, replay, torn last row after a power
// loss, and the has-data life-cycle (persisted, cleared only by a confirmed download).
#include "mission_log/mission_log.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "config.h"
#include "float_common.h"
#include "mission_log/record.h"
#include "support/fakes.h"

namespace fs::mission_log {
namespace {

constexpr const char* kPath = "/mission/current_profile.csv";

Record sample(float t, const char* phase = "hold_deep", RecordKind kind = RecordKind::Judge) {
  Record r;
  setCompany(r, "EX01");
  r.profile_id = 1;
  r.time_s = t;
  r.pressure_kpa = 118.73f;
  r.depth_m = 2.52f;
  setPhase(r, phase);
  r.sensor_depth_m = 1.94f;
  r.syringe_u = 0.121f;
  r.kind = kind;
  r.depth_top_m = 1.92f;
  r.depth_bottom_m = 2.52f;
  return r;
}

std::vector<Record> readAll(MissionLog& log, uint32_t* skipped = nullptr) {
  std::vector<Record> out;
  MissionLog::Reader reader(log);
  Record r;
  while (reader.next(r)) out.push_back(r);
  if (skipped != nullptr) *skipped = reader.skipped();
  return out;
}

TEST(Record, CsvRowHasTheSpecColumnsInOrderAndRoundTrips) {
  EXPECT_EQ(
      std::string(kCsvHeader)
          .rfind("company_number,profile_id,time_s,pressure_kpa,depth_m,phase,sensor_depth_m,seq,syringe_u,",
                 0),
      0u);
  Record r = sample(35.0f);
  r.seq = 57;
  r.mission = 3;
  r.utc_ms = 1765660000123ull;
  r.current_ma = 243.4f;
  char row[kMaxRowLen + 8];
  const size_t n = formatCsvRow(r, row, sizeof row);
  ASSERT_GT(n, 0u);
  const std::string s(row, n);
  EXPECT_NE(s.find(",1765660000123,0,243,"), std::string::npos) << "utc_ms, hil, current_ma (whole mA)";
  EXPECT_EQ(s.rfind("EX01,1,35.00,118.73,2.52,hold_deep,1.94,57,0.1210,3,judge,1.92,2.52,1765660000123,", 0),
            0u)
      << s;
  EXPECT_EQ(s.substr(s.size() - 2), "\r\n");
  Record back;
  ASSERT_TRUE(parseCsvRow(row, n, back));
  EXPECT_STREQ(back.company, "EX01");
  EXPECT_EQ(back.seq, 57u);
  EXPECT_FLOAT_EQ(back.time_s, 35.0f);
  EXPECT_STREQ(back.phase, "hold_deep");
  EXPECT_EQ(back.kind, RecordKind::Judge);
  EXPECT_EQ(back.utc_ms, 1765660000123ull);
  EXPECT_FLOAT_EQ(back.depth_top_m, 1.92f);
  EXPECT_FLOAT_EQ(back.current_ma, 243.0f);
}

TEST(Record, DamagedOrTornRowsAreRejected) {
  Record r = sample(5.0f);
  r.seq = 2;
  char row[kMaxRowLen + 8];
  const size_t n = formatCsvRow(r, row, sizeof row);
  Record out;
  std::string bad(row, n);
  bad[5] = '7';  // one flipped digit
  EXPECT_FALSE(parseCsvRow(bad.data(), bad.size(), out));
  for (size_t cut = 1; cut < n - 2; ++cut) EXPECT_FALSE(parseCsvRow(row, cut, out)) << "cut at " << cut;
  EXPECT_FALSE(parseCsvRow(kCsvHeader, std::strlen(kCsvHeader), out));
  // Flash garbage after a valid row (a torn write, then the seal): the NUL must not end the row
  // early and let its CRC field read as valid (crashes/mission_log-log_nul_in_row).
  std::string garbage(row, n - 2);  // without "\r\n"
  garbage += std::string("\0\x0f~torn", 7);
  EXPECT_FALSE(parseCsvRow(garbage.data(), garbage.size(), out));
}

TEST(Record, PhaseTextCannotBreakTheCsv) {
  Record r;
  setPhase(r, "emergency,stop \"x\"\r\n");
  EXPECT_STREQ(r.phase, "emergency_stop__x___");
}

TEST(Record, JsonAlwaysFitsAFrameWithExplicitReferences) {
  Record r = sample(35.0f);
  r.seq = 57;
  char json[kReplyTextLen];
  ASSERT_GT(formatJson(r, json, sizeof json), 0u);
  EXPECT_STREQ(
      json,
      "{\"company_number\":\"EX01\",\"profile_id\":1,\"time_s\":35.00,\"pressure_kpa\":118.73,\"depth_m\":2."
      "52,"
      "\"phase\":\"hold_deep\",\"sensor_depth_m\":1.94,\"syringe_u\":0.1210,\"seq\":57,\"kind\":\"judge\","
      "\"ref\":\"bottom\",\"depth_top_m\":1.92,\"depth_bottom_m\":2.52}");
  // Worst case: a long company, a long event phase, UTC and big numbers still give valid JSON.
  setCompany(r, "ABCDEFGHIJKLMNO");
  setPhase(r, "descent_timeout:hold_incomplete:best=29.9s");
  r.utc_ms = 1765660000123ull;
  r.time_s = 12345.67f;
  r.seq = 4000000000u;
  r.pressure_kpa = -1234.5f;
  const size_t n = formatJson(r, json, sizeof json);
  ASSERT_GT(n, 0u);
  EXPECT_LT(n, kReplyTextLen);
  EXPECT_EQ(json[n - 1], '}');
  EXPECT_NE(std::string(json).find("\"seq\":4000000000"), std::string::npos);
}

class MissionLogTest : public ::testing::Test {
 protected:
  test::MemFileStore files;
  test::MemKeyValue kv;
};

TEST_F(MissionLogTest, AppendsRowsWithIncreasingSeqAndReplaysThem) {
  MissionLog log(files, kv, kPath);
  log.begin();
  EXPECT_FALSE(log.hasUnsentData());
  EXPECT_EQ(log.startMission(), 1);
  for (int i = 0; i < 5; ++i) {
    Record r = sample(i * 5.0f);
    ASSERT_TRUE(log.append(r));
    EXPECT_EQ(r.seq, static_cast<uint32_t>(i + 1));
    EXPECT_EQ(r.mission, 1);
  }
  EXPECT_EQ(files.files[kPath].rfind(kCsvHeader, 0), 0u);
  const auto rows = readAll(log);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_FLOAT_EQ(rows[4].time_s, 20.0f);
  EXPECT_TRUE(log.hasUnsentData());
}

TEST_F(MissionLogTest, ATornLastRowIsSkippedAndLaterRowsStayWhole) {
  {
    MissionLog log(files, kv, kPath);
    log.begin();
    log.startMission();
    for (int i = 0; i < 3; ++i) {
      Record r = sample(i * 5.0f);
      log.append(r);
    }
  }
  // Power loss in the middle of the 4th row.
  Record r4 = sample(15.0f);
  r4.seq = 4;
  char row[kMaxRowLen + 8];
  const size_t n = formatCsvRow(r4, row, sizeof row);
  files.files[kPath].append(row, n / 2);

  MissionLog log(files, kv, kPath);
  log.begin();
  EXPECT_EQ(log.recordCount(), 3u);
  EXPECT_EQ(log.tornRows(), 1u);
  EXPECT_EQ(log.lastSeq(), 3u);
  Record r = sample(20.0f);
  ASSERT_TRUE(log.append(r));
  EXPECT_EQ(r.seq, 4u);
  uint32_t skipped = 0;
  const auto rows = readAll(log, &skipped);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(skipped, 1u);
  EXPECT_FLOAT_EQ(rows[3].time_s, 20.0f);
}

TEST_F(MissionLogTest, ADamagedRowInTheMiddleIsSkippedNotTheRest) {
  MissionLog log(files, kv, kPath);
  log.begin();
  log.startMission();
  for (int i = 0; i < 4; ++i) {
    Record r = sample(i * 5.0f);
    log.append(r);
  }
  std::string& f = files.files[kPath];
  const size_t second = f.find("\r\n", f.find("\r\n", std::strlen(kCsvHeader)) + 2);
  f[second - 8] = f[second - 8] == '1' ? '2' : '1';  // corrupt a digit of the 2nd row
  uint32_t skipped = 0;
  const auto rows = readAll(log, &skipped);
  EXPECT_EQ(rows.size(), 3u);
  EXPECT_EQ(skipped, 1u);
}

TEST_F(MissionLogTest, HasDataLifeCycleSurvivesRebootsAndNeverWipesUnsentData) {
  {
    MissionLog log(files, kv, kPath);
    log.begin();
    log.startMission();
    Record r = sample(0);
    log.append(r);
    EXPECT_TRUE(log.hasUnsentData());
  }
  {  // reboot: still unsent
    MissionLog log(files, kv, kPath);
    log.begin();
    EXPECT_TRUE(log.hasUnsentData());
    // A new mission while data is unsent appends instead of wiping.
    EXPECT_EQ(log.startMission(), 2);
    Record r = sample(1);
    log.append(r);
    EXPECT_EQ(readAll(log).size(), 2u);
    EXPECT_EQ(files.files.count(std::string(kPath) + ".prev"), 0u);
    log.markDownloaded(log.lastSeq());
    EXPECT_FALSE(log.hasUnsentData());
  }
  {  // reboot: the download is remembered
    MissionLog log(files, kv, kPath);
    log.begin();
    EXPECT_FALSE(log.hasUnsentData());
    // The next mission starts a fresh file; the downloaded one is kept as .prev.
    EXPECT_EQ(log.startMission(), 3);
    EXPECT_EQ(readAll(log).size(), 0u);
    EXPECT_FALSE(log.hasUnsentData());
    Record r = sample(2);
    log.append(r);
    EXPECT_EQ(r.seq, 3u) << "seq never restarts";
    EXPECT_TRUE(log.hasUnsentData());
    EXPECT_NE(files.files[std::string(kPath) + ".prev"].find("EX01,1,1.00,"), std::string::npos);
    // A partial download does not clear it.
    log.markDownloaded(2);
    EXPECT_TRUE(log.hasUnsentData());
  }
}

TEST_F(MissionLogTest, ClearRemovesTheLogAndSeqKeepsCounting) {
  MissionLog log(files, kv, kPath);
  log.begin();
  log.startMission();
  for (int i = 0; i < 3; ++i) {
    Record r = sample(i);
    log.append(r);
  }
  EXPECT_TRUE(log.clear());
  EXPECT_FALSE(log.hasUnsentData());
  EXPECT_EQ(files.size(kPath), -1);
  log.startMission();
  Record r = sample(0);
  log.append(r);
  EXPECT_EQ(r.seq, 4u);
  MissionLog after(files, kv, kPath);
  after.begin();
  EXPECT_TRUE(after.hasUnsentData());
  EXPECT_EQ(after.lastSeq(), 4u);
}

TEST_F(MissionLogTest, AFailedWriteIsReportedAndDoesNotCountAsData) {
  MissionLog log(files, kv, kPath);
  log.begin();
  log.startMission();
  files.fail_appends = true;
  Record r = sample(0);
  EXPECT_FALSE(log.append(r));
  EXPECT_FALSE(log.hasUnsentData());
}

}  // namespace
}  // namespace fs::mission_log
