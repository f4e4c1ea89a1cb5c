// GO (and Auto Mode's autonomous mission): the pre-descent packet, then the MATE sequencer
// (lib/mission) driving the depth controller, every row written to the flash log, each phase
// outcome reported as an event. Auto missions fly at most two profiles.
#pragma once

#include "context.h"
#include "job.h"
#include "mission/sequencer.h"

namespace fs::espa {

class MissionJob final : public Job, private mission::RowSink {
 public:
  explicit MissionJob(Context& ctx) : ctx_(ctx) {}
  const char* name() const override { return auto_ ? "GO(auto)" : "GO"; }
  void start(const CommandFrame& cmd, uint32_t now_ms) override;
  bool tick(uint32_t now_ms) override;
  void abort(uint32_t now_ms) override;

  void setAuto(bool autonomous) { auto_ = autonomous; }
  bool autonomous() const { return auto_; }
  const mission::Sequencer& sequencer() const { return seq_; }
  // The plan a mission would fly now (profile settings, surface offset, cadences).
  mission::Plan plan() const;

  static constexpr float kSurfaceWaitS = 30.0f;
  static constexpr float kMinRetargetU = 0.001f;  // smaller steps are not worth a stepper retarget
  static constexpr int kAutoMaxProfiles = 2;

 private:
  void row(const mission::Row& r) override;
  void finish(uint32_t now_ms);

  Context& ctx_;
  mission::Sequencer seq_;
  bool auto_ = false;
  uint32_t start_ms_ = 0;
  uint32_t next_control_ms_ = 0;
  uint32_t next_debug_ms_ = 0;
  mission::Phase last_phase_ = mission::Phase::Idle;
  float last_u_ = -1.0f;
  bool aborted_ = false;
};

}  // namespace fs::espa
