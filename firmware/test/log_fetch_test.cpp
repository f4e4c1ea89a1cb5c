// LOG_FETCH from_seq: the whole flash log over the radio, the 1-Hz samples included (what the fit
// needs and LISTENING leaves out), announced by an exact DATA_TOTAL, resumed by seq after a radio drop,
// ended at once by STOP, and never marking the log downloaded (that is the mission's LISTENING).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "float_common.h"
#include "protocol/frames.h"
#include "support/float_rig.h"

namespace fs {
namespace {

using test::FloatRig;
using test::Reply;

struct Fetched {
  bool has_total = false;
  unsigned long total_records = 0;
  unsigned long total_bytes = 0;
  std::vector<std::string> rows;
  std::vector<long> seqs;
  bool stop = false;
  size_t samples() const {
    size_t n = 0;
    for (const std::string& r : rows) n += r.find("\"kind\":\"sample\"") != std::string::npos ? 1 : 0;
    return n;
  }
  size_t bytes() const {
    size_t n = 0;
    for (const std::string& r : rows) n += r.size() + 2;
    return n;
  }
};

Fetched since(const FloatRig& rig, size_t from) {
  Fetched out;
  for (size_t i = from; i < rig.all.size(); ++i) {
    const Reply& r = rig.all[i];
    if (r.kind != ReplyKind::Data) continue;
    if (r.text == kStopData) {
      out.stop = true;
    } else if (r.text.rfind(std::string(kDataTotal) + " ", 0) == 0) {
      out.has_total = std::sscanf(r.text.c_str() + std::strlen(kDataTotal), " %lu %lu", &out.total_records,
                                  &out.total_bytes) == 2;
    } else {
      out.rows.push_back(r.text);
      const size_t at = r.text.find("\"seq\":");
      if (at != std::string::npos) out.seqs.push_back(std::stol(r.text.substr(at + 6)));
    }
  }
  return out;
}

class LogFetchTest : public ::testing::Test {
 protected:
  FloatRig rig;
  void SetUp() override {
    rig.boot();
    rig.command("GO");
    ASSERT_TRUE(rig.runUntilIdle(20 * 60 * 1000));
    ASSERT_EQ(rig.lastHeartbeat()->text, kFloatIdleWithData);
  }
};

TEST_F(LogFetchTest, SendsEveryRowWithTheSamplesAndLeavesTheDownloadToListening) {
  size_t from = rig.all.size();
  rig.command("LOG_FETCH 1");
  ASSERT_TRUE(rig.runUntilIdle(10 * 60 * 1000));
  const Fetched whole = since(rig, from);
  ASSERT_TRUE(whole.has_total);
  ASSERT_TRUE(whole.stop);
  EXPECT_EQ(whole.total_records, whole.rows.size());
  EXPECT_EQ(whole.total_bytes, whole.bytes());
  EXPECT_GT(whole.samples(), 100u) << "a whole MATE mission at 1 Hz";
  for (size_t i = 1; i < whole.seqs.size(); ++i)
    EXPECT_EQ(whole.seqs[i], whole.seqs[i - 1] + 1) << "no row left out";
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdleWithData) << "the mission is still to be downloaded";

  from = rig.all.size();
  rig.command("LISTENING");
  ASSERT_TRUE(rig.runUntilIdle(10 * 60 * 1000));
  const Fetched download = since(rig, from);
  EXPECT_EQ(download.samples(), 0u);
  EXPECT_EQ(download.rows.size() + whole.samples(), whole.rows.size())
      << "LISTENING: every row but the samples";
}

TEST_F(LogFetchTest, ARadioDropEndsItAndFromTheNextSeqTheTwoPartsAreTheWholeLog) {
  FloatRig twin;  // the same mission, fetched on a clean link
  twin.boot();
  twin.command("GO");
  ASSERT_TRUE(twin.runUntilIdle(20 * 60 * 1000));
  size_t from = twin.all.size();
  twin.command("LOG_FETCH 1");
  ASSERT_TRUE(twin.runUntilIdle(10 * 60 * 1000));
  const Fetched reference = since(twin, from);
  ASSERT_TRUE(reference.stop);

  int rows = 0;
  rig.radio.deliver_if = [&](const std::vector<uint8_t>& raw) {
    ReplyFrame f{};
    if (!decodeReplyFrame(raw.data(), raw.size(), f)) return true;
    if (f.kind != static_cast<uint8_t>(ReplyKind::Data) || f.text[0] != '{') return true;
    return ++rows < 40;  // the 40th row never gets through
  };
  from = rig.all.size();
  rig.command("LOG_FETCH 1");
  rig.run(5000);
  rig.radio.deliver_if = nullptr;
  ASSERT_TRUE(rig.runUntilIdle(10000));
  const Fetched first = since(rig, from);
  ASSERT_FALSE(first.stop) << "a row not delivered ends the fetch without STOP_DATA";
  ASSERT_GE(first.seqs.size(), 30u);

  from = rig.all.size();
  rig.command("LOG_FETCH " + std::to_string(first.seqs.back() + 1));
  ASSERT_TRUE(rig.runUntilIdle(10 * 60 * 1000));
  const Fetched second = since(rig, from);
  ASSERT_TRUE(second.stop);
  EXPECT_EQ(second.total_records, second.rows.size()) << "the total counts what this attempt sends";
  std::set<long> held(first.seqs.begin(), first.seqs.end());
  for (long s : second.seqs) EXPECT_TRUE(held.insert(s).second) << "seq " << s << " sent twice";
  EXPECT_EQ(held, std::set<long>(reference.seqs.begin(), reference.seqs.end()));
}

TEST_F(LogFetchTest, StopEndsItAtOnce) {
  const size_t from = rig.all.size();
  rig.command("LOG_FETCH 1");
  rig.run(300);  // counting done, rows going out
  rig.command("STOP");
  ASSERT_TRUE(rig.runUntilIdle(2000));
  const Fetched f = since(rig, from);
  EXPECT_FALSE(f.stop) << "no STOP_DATA after STOP";
  EXPECT_LT(f.rows.size(), 40u);
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdleWithData) << "the data stays on the float";
}

}  // namespace
}  // namespace fs
