// The pool-side judge, fed only with ground truth: finds each profile's deep hold (bottom of the
// float within 2.5 +- 0.33 m for 30 s) and shallow hold (top within 0.40 +- 0.33 m for 30 s), in
// order, and the surface breaches between the first dive and the last hold. It never looks at what
// the firmware believes.
#pragma once

#include <string>
#include <vector>

#include "config.h"

namespace fs::sim {

struct JudgeRules {
  int profiles = config::PROFILE_COUNT;
  double deep_target_bottom_m = config::DEEP_TARGET_BOTTOM_M;
  double shallow_target_top_m = config::SHALLOW_TARGET_TOP_M;
  double tolerance_m = config::DEPTH_TOLERANCE_M;
  double hold_s = config::HOLD_S;
  double dive_start_top_m = 0.5;  // profile 1 begins when the top passes this depth
  int packets_per_hold = 7;       // t = 0, 5, ..., 30 s of the hold
  double packet_period_s = config::JUDGE_PACKET_PERIOD_MS / 1000.0;
  double packet_spacing_tolerance_s = 0.5;
};

struct HoldResult {
  int profile = 0;
  std::string kind;       // "deep" (bottom reference) or "shallow" (top reference)
  double target_m = 0.0;  // of the referenced end
  double start_s = 0.0;
  double end_s = 0.0;
  double mean_err_m = 0.0;  // signed, positive = too deep
  double rms_err_m = 0.0;
  double max_err_m = 0.0;  // largest |error|
  int samples = 0;
};

struct ProfileResult {
  int profile = 0;
  double start_s = -1.0;
  double end_s = -1.0;  // shallow hold completed
  bool deep_hold = false;
  bool shallow_hold = false;
  bool surface_breach = false;  // top above the waterline (or pressed against the ice) at any time
  double min_top_m = 1e9;
};

class MissionJudge {
 public:
  explicit MissionJudge(JudgeRules rules = {}) : rules_(rules) {}

  void sample(double t_s, double top_m, double bottom_m);
  bool complete() const { return state_ == State::Done; }
  bool started() const { return state_ != State::WaitDive; }
  int currentProfile() const { return profile_; }  // 1-based; 0 before the first dive
  const std::vector<HoldResult>& holds() const { return holds_; }
  const std::vector<ProfileResult>& profiles() const { return profiles_; }
  const JudgeRules& rules() const { return rules_; }

 private:
  enum class State { WaitDive, SeekDeep, SeekShallow, Done };
  void startRun(double t_s);
  bool finishIfHeld(double t_s, const char* kind, double target);

  JudgeRules rules_;
  State state_ = State::WaitDive;
  int profile_ = 0;
  bool in_band_ = false;
  double run_start_s_ = 0.0;
  std::vector<std::pair<double, double>> run_;  // (t, error) of the current in-band run
  std::vector<HoldResult> holds_;
  std::vector<ProfileResult> profiles_;
};

}  // namespace fs::sim
