// GO (and Auto Mode's autonomous mission): the pre-descent packet, then the MATE sequencer
// (lib/mission) driving the depth controller, every row written to the flash log, each phase
// outcome reported as an event. Auto missions fly at most two profiles.
//
// Sensor faults (sensor_watch.h), each logged as an event row and answered with a safe action:
//   depth not trusted (Bar02 invalid or stuck): the syringe goes to the slow-sink position (safe
//     under ice) while the mission clock runs on; control resumes once the depth is trusted again.
//     Still untrusted after kParkAfterMs, or at the mission's end (surfacing blind is not safe):
//     safe park.
//   battery low: safe park (a float that loses power mid-ascent stops wherever it is).
//   TOF lost: logged; the moves go on within the counted stroke (stopping under ice is no safer).
// Safe park: the mission is aborted, the syringe set slightly heavy (Context::safeSinkU) so the float
// sinks slowly to the pool bottom and stays there; the log keeps everything for the download.
// A checkpoint (boot_state.h) lets a mission continue after an ESPA reset under water (resume()).
#pragma once

#include "boot_state.h"
#include "context.h"
#include "job.h"
#include "mission/sequencer.h"

namespace fs::espa {

class MissionJob final : public Job, private mission::RowSink {
 public:
  explicit MissionJob(Context& ctx) : ctx_(ctx) {}
  const char* name() const override { return auto_ ? "GO(auto)" : "GO"; }
  // Blue while waiting at the surface for recovery, cyan while the depth controller flies.
  LEDState led() const override {
    return seq_.phase() == mission::Phase::SurfaceWait ? LEDState::PROFILE : LEDState::PID_CONTROL;
  }
  void start(const CommandFrame& cmd, uint32_t now_ms) override;
  bool tick(uint32_t now_ms) override;
  void abort(uint32_t now_ms) override;

  // Continues the checkpointed mission after a reset under water (no pre-descent packet; the log
  // goes on with the same mission number and clock).
  void resume(const MissionCheckpoint& cp, uint32_t now_ms);
  bool parked() const { return parked_; }

  void setAuto(bool autonomous) { auto_ = autonomous; }
  bool autonomous() const { return auto_; }
  const mission::Sequencer& sequencer() const { return seq_; }
  // The plan a mission would fly now (profile settings, surface offset, cadences).
  mission::Plan plan() const;

  static constexpr float kSurfaceWaitS = 30.0f;
  static constexpr float kMinRetargetU = 0.001f;  // smaller steps are not worth a stepper retarget
  static constexpr int kAutoMaxProfiles = 2;
  static constexpr uint32_t kParkAfterMs = 30000;
  // After a resume the float may still be moving, the syringe where the reset left it: hold the
  // depth it is at (never shallower than the shallow hold) this long, then fly the leg from rest.
  static constexpr uint32_t kResumeSettleMs = 15000;

 private:
  void row(const mission::Row& r) override;
  void finish(uint32_t now_ms);
  // Sensor transitions of this tick; true when the mission ended in a safe park.
  bool answerSensorFaults(uint32_t now_ms);
  void park(uint32_t now_ms, const char* why);
  void logEvent(uint32_t now_ms, const char* text);
  void saveCheckpoint();

  Context& ctx_;
  mission::Sequencer seq_;
  bool auto_ = false;
  uint32_t start_ms_ = 0;
  uint32_t next_control_ms_ = 0;
  uint32_t next_debug_ms_ = 0;
  mission::Phase last_phase_ = mission::Phase::Idle;
  float last_u_ = -1.0f;
  bool aborted_ = false;
  bool parked_ = false;
  char park_cause_[40] = {};  // why it parked, for the safe_action signal
  bool settling_ = false;
  bool settle_target_set_ = false;
  uint32_t settle_until_ms_ = 0;
  float settle_target_m_ = 0;
  int cp_profile_ = -1;
  mission::Phase cp_phase_ = mission::Phase::Idle;
};

}  // namespace fs::espa
