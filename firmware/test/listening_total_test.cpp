// LISTENING and LISTENING_FROM announce their total first: "DATA_TOTAL <records> <bytes>" counts exactly
// the record packets the replay then sends and their bytes as ESPB prints them ("\r\n" included).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "float_common.h"
#include "support/float_rig.h"

namespace fs {
namespace {

using test::FloatRig;
using test::Reply;

struct Replay {
  bool has_total = false;
  unsigned long total_records = 0;
  unsigned long total_bytes = 0;
  bool total_first = false;  // DATA_TOTAL came before any record
  std::vector<std::string> records;
  bool stop = false;
  size_t bytes() const {
    size_t n = 0;
    for (const std::string& r : records) n += r.size() + 2;
    return n;
  }
};

Replay replaySince(const FloatRig& rig, size_t from) {
  Replay out;
  for (size_t i = from; i < rig.all.size(); ++i) {
    const Reply& r = rig.all[i];
    if (r.kind != ReplyKind::Data) continue;
    if (r.text == kStopData) {
      out.stop = true;
    } else if (r.text.rfind(std::string(kDataTotal) + " ", 0) == 0) {
      EXPECT_FALSE(out.has_total) << "one total per replay";
      out.has_total = true;
      out.total_first = out.records.empty();
      EXPECT_EQ(std::sscanf(r.text.c_str() + std::strlen(kDataTotal), " %lu %lu", &out.total_records,
                            &out.total_bytes),
                2)
          << r.text;
    } else {
      out.records.push_back(r.text);
    }
  }
  return out;
}

class ListeningTotalTest : public ::testing::Test {
 protected:
  FloatRig rig;
  void SetUp() override {
    rig.boot();
    rig.command("GO");
    ASSERT_TRUE(rig.runUntilIdle(20 * 60 * 1000));
    ASSERT_EQ(rig.lastHeartbeat()->text, kFloatIdleWithData);
  }
};

TEST_F(ListeningTotalTest, TheTotalComesFirstAndCountsEveryRecordAndByteSent) {
  const size_t from = rig.all.size();
  rig.command("LISTENING");
  ASSERT_TRUE(rig.runUntilIdle(120000));
  const Replay r = replaySince(rig, from);
  ASSERT_TRUE(r.has_total);
  EXPECT_TRUE(r.total_first);
  ASSERT_TRUE(r.stop);
  ASSERT_GT(r.records.size(), 10u) << "a whole mission: pre-descent and judge packets";
  EXPECT_EQ(r.total_records, r.records.size());
  EXPECT_EQ(r.total_bytes, r.bytes());
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdle) << "the total does not stop the log being marked";
}

TEST_F(ListeningTotalTest, ListeningFromCountsOnlyTheRecordsItResends) {
  FloatRig& f = rig;
  size_t from = f.all.size();
  f.command("LISTENING");
  ASSERT_TRUE(f.runUntilIdle(120000));
  const Replay whole = replaySince(f, from);
  ASSERT_GT(whole.records.size(), 6u);
  const size_t at = whole.records[5].find("\"seq\":");
  ASSERT_NE(at, std::string::npos);
  const long seq = std::stol(whole.records[5].substr(at + 6));

  from = f.all.size();
  f.command("LISTENING_FROM " + std::to_string(seq));
  ASSERT_TRUE(f.runUntilIdle(120000));
  const Replay part = replaySince(f, from);
  ASSERT_TRUE(part.has_total);
  EXPECT_TRUE(part.total_first);
  EXPECT_EQ(part.records.size(), whole.records.size() - 5);
  EXPECT_EQ(part.total_records, part.records.size());
  EXPECT_EQ(part.total_bytes, part.bytes());
}

TEST_F(ListeningTotalTest, AnEmptyLogAnnouncesZeroThenStopData) {
  rig.command("CLEAR_SD");
  ASSERT_TRUE(rig.runUntilIdle(10000));
  const size_t from = rig.all.size();
  rig.command("LISTENING");
  ASSERT_TRUE(rig.runUntilIdle(10000));
  const Replay r = replaySince(rig, from);
  ASSERT_TRUE(r.has_total);
  EXPECT_EQ(r.total_records, 0u);
  EXPECT_EQ(r.total_bytes, 0u);
  EXPECT_TRUE(r.records.empty());
  EXPECT_TRUE(r.stop);
}

TEST_F(ListeningTotalTest, StopWhileCountingEndsTheReplayAtOnce) {
  const size_t from = rig.all.size();
  rig.command("LISTENING");
  rig.command("STOP");
  ASSERT_TRUE(rig.runUntilIdle(5000));
  const Replay r = replaySince(rig, from);
  EXPECT_FALSE(r.has_total) << "STOP came while the log was still being counted";
  EXPECT_FALSE(r.stop) << "no STOP_DATA after STOP";
  EXPECT_TRUE(r.records.empty());
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdleWithData) << "the data stays on the float";
}

}  // namespace
}  // namespace fs
