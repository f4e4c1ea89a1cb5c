// The generated parameter accessors (args::<Name>, commands_gen.h) read each parameter from the slot
// the table gives it: a frame built the way ESPB builds it (protocol::setParam from the table) reads
// back through args::<Name> with every value in place.
#include <gtest/gtest.h>

#include <cstring>

#include "float_common.h"
#include "protocol/params.h"

namespace fs {
namespace {

CommandFrame frameFor(Cmd number, std::initializer_list<double> values, const char* text = nullptr) {
  const CommandSpec* spec = findCommand(number);
  EXPECT_NE(spec, nullptr);
  CommandFrame f{};
  f.command = static_cast<uint8_t>(number);
  size_t i = 0;
  for (double v : values) {
    while (spec->params[i].kind == ParamKind::Text) ++i;  // text goes in by setTextParam below
    protocol::setParam(f, spec->params[i++], v);
  }
  if (text != nullptr) protocol::setTextParam(f, spec->params[0], text, std::strlen(text));
  return f;
}

TEST(CommandArgs, ProfileSetReadsEverySlotOfTheTable) {
  const CommandFrame f = frameFor(Cmd::ProfileSet, {2, 2.25, 0.5, 0.2, 45, 200, 150});
  const args::ProfileSet a = args::ProfileSet::of(f);
  EXPECT_EQ(a.count, 2);
  EXPECT_FLOAT_EQ(a.deep_bottom_m, 2.25f);
  EXPECT_FLOAT_EQ(a.shallow_top_m, 0.5f);
  EXPECT_FLOAT_EQ(a.tolerance_m, 0.2f);
  EXPECT_FLOAT_EQ(a.hold_s, 45.0f);
  EXPECT_FLOAT_EQ(a.descent_timeout_s, 200.0f);
  EXPECT_FLOAT_EQ(a.ascent_timeout_s, 150.0f);
}

TEST(CommandArgs, CascadeSetValueSitsBehindItsSixteenCharacterName) {
  const CommandFrame f = frameFor(Cmd::CascadeSet, {0.65}, "drag_per_m");
  const args::CascadeSet a = args::CascadeSet::of(f);
  EXPECT_STREQ(a.name, "drag_per_m");
  EXPECT_FLOAT_EQ(a.value, 0.65f);
  const CommandFrame longest = frameFor(Cmd::CascadeSet, {-3}, "abcdefghijklmno");  // 15 characters
  EXPECT_STREQ(args::CascadeSet::of(longest).name, "abcdefghijklmno");
  EXPECT_FLOAT_EQ(args::CascadeSet::of(longest).value, -3.0f);
}

TEST(CommandArgs, IntegerAndU64ParametersKeepTheirExactValue) {
  EXPECT_EQ(args::TimeSync::of(frameFor(Cmd::TimeSync, {1797198957177.0})).unix_ms, 1797198957177ull);
  EXPECT_EQ(args::TestSteps::of(frameFor(Cmd::TestSteps, {-23494})).n, -23494);
  EXPECT_EQ(args::TestFreq::of(frameFor(Cmd::TestFreq, {65535})).freq, 65535);
  EXPECT_EQ(args::ListeningFrom::of(frameFor(Cmd::ListeningFrom, {2147483647.0})).from_seq, 2147483647);
  EXPECT_STREQ(args::CompanySet::of(frameFor(Cmd::CompanySet, {}, "EX_42")).company, "EX_42");
}

TEST(CommandArgs, TheTableSaysHowEachCommandRuns) {
  for (const CommandSpec& c : kCommands) {
    EXPECT_EQ(c.runs == CommandRun::Job, c.job != JobId::None) << c.name;
    EXPECT_EQ(c.reply == CommandReply::Ack,
              std::strcmp(c.ack, kAckIsData) != 0 && std::strcmp(c.ack, kAckIsLivePacket) != 0)
        << c.name;
    if (c.motion) {
      EXPECT_EQ(c.runs, CommandRun::Job) << c.name << ": a command that moves the float is a job";
    }
  }
  EXPECT_EQ(findCommand(Cmd::Stop)->runs, CommandRun::Stop);
}

}  // namespace
}  // namespace fs
