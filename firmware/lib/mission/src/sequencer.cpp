#include "mission/sequencer.h"

#include <cmath>
#include <cstdio>

namespace fs::mission {
namespace {
bool reached(uint32_t now_ms, uint32_t at_ms) {
  return static_cast<int32_t>(now_ms - at_ms) >= 0;
}
}  // namespace

const char* phaseLabel(Phase p) {
  switch (p) {
    case Phase::Idle:
      return phase::kIdle;
    case Phase::Descent:
      return phase::kDescent;
    case Phase::DeepHold:
      return phase::kDeepHold;
    case Phase::Ascent:
      return phase::kAscent;
    case Phase::ShallowHold:
      return phase::kShallowHold;
    case Phase::SurfaceWait:
      return phase::kSurfaceWait;
    case Phase::Done:
      return phase::kDone;
    case Phase::Aborted:
      return phase::kAborted;
  }
  return "?";
}

const char* outcomeName(HoldOutcome o) {
  switch (o) {
    case HoldOutcome::Pending:
      return "pending";
    case HoldOutcome::Held:
      return "held";
    case HoldOutcome::NeverInBand:
      return "never_in_band";
    case HoldOutcome::HoldIncomplete:
      return "hold_incomplete";
    case HoldOutcome::Aborted:
      return "aborted";
  }
  return "?";
}

int Sequencer::packetsPerHold() const {
  return static_cast<int>(
             std::floor(plan_.hold_s * 1000.0f / static_cast<float>(plan_.judge_period_ms) + 1e-3f)) +
         1;
}

HoldOutcome Sequencer::deepOutcome(int profile) const {
  return profile >= 1 && profile <= kMaxProfiles ? deep_[profile - 1] : HoldOutcome::Pending;
}

HoldOutcome Sequencer::shallowOutcome(int profile) const {
  return profile >= 1 && profile <= kMaxProfiles ? shallow_[profile - 1] : HoldOutcome::Pending;
}

void Sequencer::resume(const Plan& plan, uint32_t now_ms, int profile, Phase phase, float mission_time_s) {
  start(plan, now_ms);
  // Unsigned arithmetic: the clock may start "before" this boot's zero and still count right.
  start_ms_ = now_ms - static_cast<uint32_t>(mission_time_s > 0.0f ? mission_time_s * 1000.0f : 0.0f);
  profile_ = profile < 1 ? 1 : (profile > plan_.count ? plan_.count : profile);
  switch (phase) {
    case Phase::Ascent:
    case Phase::ShallowHold:
      enter(Phase::Ascent, now_ms);
      break;
    case Phase::SurfaceWait:
    case Phase::Done:
      enter(Phase::SurfaceWait, now_ms);
      break;
    default:
      enter(Phase::Descent, now_ms);
      break;
  }
}

void Sequencer::start(const Plan& plan, uint32_t now_ms) {
  plan_ = plan;
  if (plan_.count < 1) plan_.count = 1;
  if (plan_.count > kMaxProfiles) plan_.count = kMaxProfiles;
  if (plan_.judge_period_ms == 0) plan_.judge_period_ms = 5000;
  if (plan_.sample_period_ms == 0) plan_.sample_period_ms = 1000;
  if (plan_.capture_m <= 0.0f) plan_.capture_m = plan_.tolerance_m;
  if (plan_.band_margin_m < 0.0f || plan_.band_margin_m > 0.5f * plan_.tolerance_m) {
    plan_.band_margin_m = 0.25f * plan_.tolerance_m;  // tiny pool tolerances keep most of their band
  }
  for (int i = 0; i < kMaxProfiles; ++i) deep_[i] = shallow_[i] = HoldOutcome::Pending;
  start_ms_ = now_ms;
  judge_rows_ = 0;
  profile_ = 1;
  next_sample_ms_ = now_ms + plan_.sample_period_ms;
  enter(Phase::Descent, now_ms);
}

void Sequencer::enter(Phase p, uint32_t now_ms) {
  phase_ = p;
  if (p == Phase::Descent || p == Phase::Ascent || p == Phase::SurfaceWait) {
    phase_start_ms_ = now_ms;
    best_hold_s_ = 0;
  }
  next_judge_ms_ = now_ms;  // a judge row on the phase's (or hold's) first valid sample
  hold_index_ = 0;
  missed_slot_ = false;
  hold_start_ms_ = now_ms;
}

float Sequencer::target() const {
  switch (phase_) {
    case Phase::Descent:
    case Phase::DeepHold:
      return plan_.deep_bottom_m;
    case Phase::Ascent:
    case Phase::ShallowHold:
      return plan_.shallow_top_m + plan_.float_length_m;
    default:
      return plan_.surface_offset_m + plan_.float_length_m;
  }
}

bool Sequencer::captured(const Sample& s) const {
  const float capture = std::fmin(plan_.capture_m, plan_.tolerance_m - plan_.band_margin_m);
  if (deepPhase()) return std::fabs(s.bottom_m - plan_.deep_bottom_m) <= capture;
  return std::fabs(s.top_m - plan_.shallow_top_m) <= capture;
}

bool Sequencer::inBand(const Sample& s) const {
  const float band = plan_.tolerance_m - plan_.band_margin_m;
  if (deepPhase()) return std::fabs(s.bottom_m - plan_.deep_bottom_m) <= band;
  return std::fabs(s.top_m - plan_.shallow_top_m) <= band;
}

void Sequencer::emit(RowSink& sink, RowKind kind, uint32_t now_ms, const char* phase, const Sample& s,
                     int hold_index) {
  Row r;
  r.kind = kind;
  r.profile = static_cast<uint16_t>(phase_ == Phase::SurfaceWait ? 0 : profile_);
  r.time_s = missionTime(now_ms);
  r.phase = phase;
  r.depth_m = deepPhase() ? s.bottom_m : s.top_m;
  r.sample = s;
  r.hold_index = hold_index;
  if (kind == RowKind::Judge) ++judge_rows_;
  sink.row(r);
}

void Sequencer::finishPhase(uint32_t now_ms, HoldOutcome o, const Sample& s, RowSink& sink) {
  const bool deep = deepPhase();
  (deep ? deep_ : shallow_)[profile_ - 1] = o;
  if (o == HoldOutcome::HoldIncomplete) {
    std::snprintf(event_, sizeof event_, "%s:hold_incomplete:best=%.1fs",
                  deep ? "descent_timeout" : "ascent_timeout", static_cast<double>(best_hold_s_));
  } else if (o == HoldOutcome::NeverInBand) {
    std::snprintf(event_, sizeof event_, "%s:never_in_band", deep ? "descent_timeout" : "ascent_timeout");
  } else {
    std::snprintf(event_, sizeof event_, "%s:held", deep ? phase::kDeepHold : phase::kShallowHold);
  }
  emit(sink, RowKind::Event, now_ms, event_, s, -1);
  if (deep) {
    enter(Phase::Ascent, now_ms);
  } else if (profile_ < plan_.count) {
    ++profile_;
    enter(Phase::Descent, now_ms);
  } else {
    enter(Phase::SurfaceWait, now_ms);
  }
}

Command Sequencer::tick(uint32_t now_ms, const Sample& s, RowSink& sink) {
  Command cmd;
  if (phase_ == Phase::Idle || finished()) return cmd;
  if (s.valid) last_ = s;

  if (s.valid && reached(now_ms, next_sample_ms_)) {
    emit(sink, RowKind::Sample, now_ms, phaseLabel(phase_), s, -1);
    next_sample_ms_ += plan_.sample_period_ms;
    if (reached(now_ms, next_sample_ms_)) next_sample_ms_ = now_ms + plan_.sample_period_ms;  // after a gap
  }

  const uint32_t phase_elapsed = now_ms - phase_start_ms_;
  switch (phase_) {
    case Phase::Descent:
    case Phase::Ascent: {
      const bool descending = phase_ == Phase::Descent;
      if (s.valid && captured(s)) {
        enter(descending ? Phase::DeepHold : Phase::ShallowHold, now_ms);
        break;  // the hold's t = 0 row is written below
      }
      const float timeout_s = descending ? plan_.descent_timeout_s : plan_.ascent_timeout_s;
      if (static_cast<float>(phase_elapsed) >= timeout_s * 1000.0f) {
        finishPhase(now_ms, best_hold_s_ > 0 ? HoldOutcome::HoldIncomplete : HoldOutcome::NeverInBand, s,
                    sink);
        break;
      }
      if (s.valid && reached(now_ms, next_judge_ms_)) {
        emit(sink, RowKind::Judge, now_ms, phaseLabel(phase_), s, -1);
        next_judge_ms_ += plan_.judge_period_ms;
      }
      break;
    }
    default:
      break;
  }

  switch (phase_) {
    case Phase::DeepHold:
    case Phase::ShallowHold: {
      const bool deep = phase_ == Phase::DeepHold;
      const float timeout_s = deep ? plan_.descent_timeout_s : plan_.ascent_timeout_s;
      const float held_s = static_cast<float>(now_ms - hold_start_ms_) / 1000.0f;
      if (s.valid && !inBand(s)) {
        if (held_s > best_hold_s_) best_hold_s_ = held_s;
        std::snprintf(event_, sizeof event_, "%s:left_band:held=%.1fs", phaseLabel(phase_),
                      static_cast<double>(held_s));
        emit(sink, RowKind::Event, now_ms, event_, s, -1);
        phase_ = deep ? Phase::Descent : Phase::Ascent;  // keep the phase timer, search again
        next_judge_ms_ = now_ms + plan_.judge_period_ms;
        break;
      }
      if (!s.valid && reached(now_ms, next_judge_ms_)) missed_slot_ = true;
      if (s.valid && reached(now_ms, next_judge_ms_)) {
        // A packet due while the depth was not valid (sensor fault) comes late: the judges need 7
        // packets 5 s apart, so the hold starts again from this packet rather than show the gap.
        if (hold_index_ > 0 && missed_slot_) {
          std::snprintf(event_, sizeof event_, "%s:restarted:depth_gap=%.1fs", phaseLabel(phase_),
                        static_cast<double>(now_ms - next_judge_ms_) / 1000.0);
          emit(sink, RowKind::Event, now_ms, event_, s, -1);
          hold_start_ms_ = now_ms;
          hold_index_ = 0;
        }
        missed_slot_ = false;
        emit(sink, RowKind::Judge, now_ms, phaseLabel(phase_), s, hold_index_);
        const bool last = hold_index_ + 1 >= packetsPerHold();
        ++hold_index_;
        next_judge_ms_ = hold_start_ms_ + static_cast<uint32_t>(hold_index_) * plan_.judge_period_ms;
        if (last) {
          best_hold_s_ = held_s;
          finishPhase(now_ms, HoldOutcome::Held, s, sink);
          break;
        }
      }
      if (static_cast<float>(now_ms - phase_start_ms_) >= timeout_s * 1000.0f) {
        if (held_s > best_hold_s_) best_hold_s_ = held_s;
        finishPhase(now_ms, HoldOutcome::HoldIncomplete, s, sink);
      }
      break;
    }
    case Phase::SurfaceWait:
      if (static_cast<float>(now_ms - phase_start_ms_) >= plan_.surface_wait_s * 1000.0f) {
        emit(sink, RowKind::Event, now_ms, "surface_wait:done", s, -1);
        phase_ = Phase::Done;
      }
      break;
    default:
      break;
  }

  if (!finished()) {
    cmd.control = true;
    cmd.target_bottom_m = target();
  }
  return cmd;
}

void Sequencer::abort(uint32_t now_ms, RowSink& sink, const char* reason) {
  if (phase_ == Phase::Idle || finished()) return;
  if (profile_ >= 1 && profile_ <= kMaxProfiles) {
    if (deepPhase() && deep_[profile_ - 1] == HoldOutcome::Pending)
      deep_[profile_ - 1] = HoldOutcome::Aborted;
    if (shallow_[profile_ - 1] == HoldOutcome::Pending) shallow_[profile_ - 1] = HoldOutcome::Aborted;
  }
  std::snprintf(event_, sizeof event_, "aborted:%s", reason);
  emit(sink, RowKind::Event, now_ms, event_, last_, -1);
  phase_ = Phase::Aborted;
}

}  // namespace fs::mission
