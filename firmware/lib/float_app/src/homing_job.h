// HOME_MOTOR and the boot homing: runs Motion's two-phase homing and reports the outcome.
#pragma once

#include "context.h"
#include "job.h"

namespace fs::espa {

class HomingJob final : public Job {
 public:
  explicit HomingJob(Context& ctx) : ctx_(ctx) {}
  const char* name() const override { return "HOME_MOTOR"; }
  LEDState led() const override { return LEDState::HOMING; }
  void start(const CommandFrame& cmd, uint32_t now_ms) override;
  bool tick(uint32_t now_ms) override;
  void abort(uint32_t now_ms) override;

 private:
  Context& ctx_;
};

}  // namespace fs::espa
