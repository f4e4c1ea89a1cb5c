#include "support/float_rig.h"

#include <gtest/gtest.h>

#include "protocol/command_line.h"
#include "protocol/frames.h"

namespace fs::test {

FloatRig::FloatRig() {
  stepper.offset = 5000;  // the piston starts somewhere mid-travel, position unknown
  pressure.setTopDepth(-0.02);
  pressure.mbar = 1013.25f;  // boot on deck: the port reads atmospheric pressure
}

void FloatRig::boot(bool expect_idle) {
  app = std::make_unique<espa::FloatApp>(
      espa::FloatHardware{radio, stepper, pressure, range, battery, files, settings, led, console, &ota});
  app->begin(now);
  if (expect_idle) {
    EXPECT_TRUE(runUntil([&] { return lastHeartbeat() != nullptr; }, 60000)) << "boot did not reach idle";
  }
}

void FloatRig::reboot(bool expect_idle) {
  app.reset();
  radio.inbox.clear();
  all.clear();
  read_index = radio.sent.size();
  boot(expect_idle);
}

void FloatRig::run(uint32_t ms, uint32_t step) {
  for (uint32_t t = 0; t < ms; t += step) {
    now += step;
    stepper.advance(step);
    if (before_tick) before_tick(*this);
    app->tick(now);
    replies();
  }
}

bool FloatRig::runUntil(const std::function<bool()>& pred, uint32_t max_ms, uint32_t step) {
  for (uint32_t t = 0; t < max_ms; t += step) {
    if (pred()) return true;
    run(step, step);
  }
  return pred();
}

uint16_t FloatRig::commandWithSeq(const std::string& line, uint16_t seq) {
  const protocol::ParsedLine p = protocol::parseCommandLine(line.data(), line.size());
  EXPECT_EQ(p.kind, protocol::LineKind::Command) << line << ": " << p.error;
  CommandFrame f = p.frame;
  f.seq = seq;
  const uint8_t* b = reinterpret_cast<const uint8_t*>(&f);
  radio.inbox.emplace_back(b, b + sizeof f);
  return seq;
}

uint16_t FloatRig::command(const std::string& line) {
  return commandWithSeq(line, next_seq++);
}

void FloatRig::probe() {
  const CommandFrame f = protocol::makeProbe();
  const uint8_t* b = reinterpret_cast<const uint8_t*>(&f);
  radio.inbox.emplace_back(b, b + sizeof f);
}

std::vector<Reply> FloatRig::replies() {
  std::vector<Reply> out;
  for (; read_index < radio.sent.size(); ++read_index) {
    const auto& raw = radio.sent[read_index];
    ReplyFrame f{};
    if (!decodeReplyFrame(raw.data(), raw.size(), f)) {
      ADD_FAILURE() << "ESPA sent a malformed frame of " << raw.size() << " bytes";
      continue;
    }
    Reply r{static_cast<ReplyKind>(f.kind), f.seq, f.flags, f.text};
    out.push_back(r);
    all.push_back(r);
  }
  return out;
}

bool FloatRig::sawText(const std::string& text) const {
  return countText(text) > 0;
}

int FloatRig::countText(const std::string& text) const {
  int n = 0;
  for (const Reply& r : all) n += r.text == text ? 1 : 0;
  return n;
}

int FloatRig::countKind(ReplyKind kind) const {
  int n = 0;
  for (const Reply& r : all) n += r.kind == kind ? 1 : 0;
  return n;
}

const Reply* FloatRig::lastHeartbeat() const {
  for (auto it = all.rbegin(); it != all.rend(); ++it) {
    if (it->kind == ReplyKind::Heartbeat) return &*it;
  }
  return nullptr;
}

bool FloatRig::runUntilIdle(uint32_t max_ms) {
  const size_t from = all.size();
  return runUntil(
      [&] {
        for (size_t i = from; i < all.size(); ++i) {
          if (all[i].kind == ReplyKind::Heartbeat) return true;
        }
        return false;
      },
      max_ms);
}

}  // namespace fs::test
