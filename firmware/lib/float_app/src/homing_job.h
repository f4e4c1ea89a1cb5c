// HOME_MOTOR and the boot homing: runs Motion's two-phase homing and reports the outcome.
#pragma once

#include "context.h"
#include "job.h"
#include "job_announcer.h"

namespace fs::espa {

class HomingJob final : public Job {
 public:
  explicit HomingJob(Context& ctx) : ctx_(ctx), announce_(ctx, "homing") {}
  const char* name() const override { return "HOME_MOTOR"; }
  LEDState led() const override { return LEDState::HOMING; }
  void start(const CommandFrame& cmd, uint32_t now_ms) override;
  bool tick(uint32_t now_ms) override;
  void abort(uint32_t now_ms) override;
  // The boot's homing: the boot job announces itself (SIG job cause=boot), so this run is silent.
  void startForBoot(const CommandFrame& cmd, uint32_t now_ms);
  // True when the homing (or the under-water TOF fix) has ended; says how, unless run for the boot.
  bool finished();
  // Upper estimate of a homing, seconds: a whole stroke out and the approach-to-threshold back at
  // the homing speed (the position before homing is unknown).
  static float expectedSeconds();

 private:
  Context& ctx_;
  JobAnnouncer announce_;
};

}  // namespace fs::espa
