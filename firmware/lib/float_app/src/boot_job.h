// The boot decision, run as a job while the command cycle is Booting: one second of surface zeroing,
// then either homing (at the surface) or, when the pressure shows the float under water
// (boot_state.h), the stored surface zero and the syringe position from the TOF without a homing
// stroke (homing ends at u = 0: a blind rise into the ice). Under water a checkpointed mission
// resumes (resumeMission()); with none the float parks slightly heavy on the bottom.
#pragma once

#include "boot_state.h"
#include "context.h"
#include "homing_job.h"
#include "job.h"
#include "job_announcer.h"

namespace fs::espa {

class BootJob final : public Job {
 public:
  BootJob(Context& ctx, HomingJob& homing) : ctx_(ctx), homing_(homing), announce_(ctx, "homing") {}
  const char* name() const override { return "booting"; }
  void start(const CommandFrame& cmd, uint32_t now_ms) override;
  bool tick(uint32_t now_ms) override;
  // Booting has no job for STOP to abort: the cycle leaves the boot and goes idle (and says so).
  void abort(uint32_t) override { announce_.end(protocol::JobResult::Aborted); }
  // Green while the surface zero is averaged, purple while homing or fixing the syringe position.
  LEDState led() const override { return zeroing_ ? LEDState::INIT : LEDState::HOMING; }

  // After tick() returned true: continue the checkpointed mission (else the float goes idle).
  bool resumeMission() const { return resume_mission_; }
  const MissionCheckpoint& checkpoint() const { return checkpoint_; }

 private:
  void decide(uint32_t now_ms);
  void afterUnderwaterFix();

  Context& ctx_;
  HomingJob& homing_;
  JobAnnouncer announce_;  // the whole boot is announced as the boot homing
  CommandFrame cmd_{};
  bool zeroing_ = true;
  bool underwater_ = false;
  bool resume_mission_ = false;
  MissionCheckpoint checkpoint_;
};

}  // namespace fs::espa
