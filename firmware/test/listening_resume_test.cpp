// LISTENING_FROM: a download cut by the radio resumes from the first record the station lacks, and the
// two replays together hold every replayable record of the log exactly once.
#include <gtest/gtest.h>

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

class ListeningResumeTest : public ::testing::Test {
 protected:
  FloatRig rig;
  void SetUp() override {
    rig.boot();
    rig.command("GO");
    ASSERT_TRUE(runUntilIdle(20 * 60 * 1000));
    ASSERT_EQ(rig.lastHeartbeat()->text, kFloatIdleWithData);
  }

  bool runUntilIdle(uint32_t max_ms) { return rig.runUntilIdle(max_ms); }

  // The record seqs of the data packets after reply `from` (STOP_DATA sets *stop).
  std::vector<long> seqsSince(size_t from, bool* stop = nullptr) const {
    std::vector<long> seqs;
    for (size_t i = from; i < rig.all.size(); ++i) {
      const Reply& r = rig.all[i];
      if (r.kind != ReplyKind::Data) continue;
      if (r.text == kStopData) {
        if (stop != nullptr) *stop = true;
        continue;
      }
      const size_t at = r.text.find("\"seq\":");
      if (at != std::string::npos) seqs.push_back(std::stol(r.text.substr(at + 6)));
    }
    return seqs;
  }
};

TEST_F(ListeningResumeTest, ResumesFromTheNextSeqAndCompletesTheLog) {
  // The reference: one full replay on a clean link (it marks the log downloaded, so it runs on a twin).
  FloatRig twin;
  twin.boot();
  twin.command("GO");
  ASSERT_TRUE(
      twin.runUntil([&] { return twin.lastHeartbeat() && twin.lastHeartbeat()->text == kFloatIdleWithData; },
                    20 * 60 * 1000));

  // First attempt: the 6th record packet never gets through, the replay aborts.
  int data_frames = 0;
  rig.radio.deliver_if = [&](const std::vector<uint8_t>& raw) {
    ReplyFrame f{};
    if (!decodeReplyFrame(raw.data(), raw.size(), f)) return true;
    if (f.kind != static_cast<uint8_t>(ReplyKind::Data) || f.text[0] != '{') return true;  // not DATA_TOTAL
    return ++data_frames < 6;
  };
  size_t from = rig.all.size();
  rig.command("LISTENING");
  rig.run(3000);
  rig.radio.deliver_if = nullptr;
  rig.run(1000);
  bool stop = false;
  const std::vector<long> first = seqsSince(from, &stop);
  ASSERT_FALSE(stop);
  ASSERT_GE(first.size(), 5u);
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdleWithData) << "an aborted replay keeps has-data";

  // Resume from one past the last seq held.
  const long next = first.back() + 1;
  from = rig.all.size();
  rig.command("LISTENING_FROM " + std::to_string(next));
  ASSERT_TRUE(runUntilIdle(60000));
  stop = false;
  const std::vector<long> second = seqsSince(from, &stop);
  EXPECT_TRUE(stop);
  ASSERT_FALSE(second.empty());
  for (long s : second) EXPECT_GE(s, next) << "LISTENING_FROM replays only seq >= from_seq";
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdle) << "a complete resumed replay marks the log downloaded";

  std::set<long> held(first.begin(), first.end());
  for (long s : second) EXPECT_TRUE(held.insert(s).second) << "seq " << s << " sent twice";
  twin.command("LISTENING");
  const size_t twin_from = twin.all.size();
  ASSERT_TRUE(twin.runUntil([&] { return twin.lastHeartbeat()->text == kFloatIdle; }, 60000));
  bool twin_stop = false;
  std::vector<long> all;
  for (size_t i = twin_from; i < twin.all.size(); ++i) {
    const Reply& r = twin.all[i];
    if (r.kind != ReplyKind::Data) continue;
    if (r.text == kStopData) {
      twin_stop = true;
      continue;
    }
    const size_t at = r.text.find("\"seq\":");
    if (at != std::string::npos) all.push_back(std::stol(r.text.substr(at + 6)));
  }
  ASSERT_TRUE(twin_stop);
  EXPECT_EQ(held, std::set<long>(all.begin(), all.end())) << "first + resumed = the whole log";
}

TEST_F(ListeningResumeTest, FromPastTheEndSendsOnlyStopData) {
  const size_t from = rig.all.size();
  rig.command("LISTENING_FROM 1000000");
  ASSERT_TRUE(runUntilIdle(10000));
  bool stop = false;
  EXPECT_TRUE(seqsSince(from, &stop).empty());
  EXPECT_TRUE(stop);
}

TEST_F(ListeningResumeTest, FromSeqZeroIsRejectedWithTheValidRange) {
  rig.command("LISTENING_FROM 0");
  rig.run(500);
  bool err = false;
  for (const Reply& r : rig.all) {
    if (r.kind == ReplyKind::Error && r.text.find("from_seq") != std::string::npos) err = true;
  }
  EXPECT_TRUE(err);
  EXPECT_EQ(rig.lastHeartbeat()->text, kFloatIdleWithData) << "nothing was replayed or marked";
}

}  // namespace
}  // namespace fs
