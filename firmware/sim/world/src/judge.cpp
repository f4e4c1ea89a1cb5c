#include "sim/judge.h"

#include <algorithm>
#include <cmath>

namespace fs::sim {

void MissionJudge::startRun(double t_s) {
  in_band_ = true;
  run_start_s_ = t_s;
  run_.clear();
}

bool MissionJudge::finishIfHeld(double t_s, const char* kind, double target) {
  if (t_s - run_start_s_ < rules_.hold_s) return false;
  HoldResult h;
  h.profile = profile_;
  h.kind = kind;
  h.target_m = target;
  h.start_s = run_start_s_;
  h.end_s = t_s;
  double sum = 0.0, sq = 0.0, mx = 0.0;
  for (const auto& [t, e] : run_) {
    sum += e;
    sq += e * e;
    mx = std::max(mx, std::fabs(e));
  }
  const double n = static_cast<double>(std::max<size_t>(1, run_.size()));
  h.samples = static_cast<int>(run_.size());
  h.mean_err_m = sum / n;
  h.rms_err_m = std::sqrt(sq / n);
  h.max_err_m = mx;
  holds_.push_back(h);
  in_band_ = false;
  run_.clear();
  return true;
}

void MissionJudge::sample(double t_s, double top_m, double bottom_m) {
  if (state_ == State::Done) return;
  if (state_ == State::WaitDive) {
    if (top_m < rules_.dive_start_top_m) return;
    state_ = State::SeekDeep;
    profile_ = 1;
    profiles_.push_back({});
    profiles_.back().profile = 1;
    profiles_.back().start_s = t_s;
  }
  ProfileResult& pr = profiles_.back();
  pr.min_top_m = std::min(pr.min_top_m, top_m);
  if (top_m <= 0.0) pr.surface_breach = true;

  const bool deep = state_ == State::SeekDeep;
  const double target = deep ? rules_.deep_target_bottom_m : rules_.shallow_target_top_m;
  const double err = (deep ? bottom_m : top_m) - target;
  if (std::fabs(err) > rules_.tolerance_m) {
    in_band_ = false;
    return;
  }
  if (!in_band_) startRun(t_s);
  run_.emplace_back(t_s, err);
  if (!finishIfHeld(t_s, deep ? "deep" : "shallow", target)) return;
  if (deep) {
    pr.deep_hold = true;
    state_ = State::SeekShallow;
    return;
  }
  pr.shallow_hold = true;
  pr.end_s = t_s;
  if (profile_ >= rules_.profiles) {
    state_ = State::Done;
    return;
  }
  ++profile_;
  state_ = State::SeekDeep;
  profiles_.push_back({});
  profiles_.back().profile = profile_;
  profiles_.back().start_s = t_s;
}

}  // namespace fs::sim
