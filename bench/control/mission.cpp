#include "mission.h"

#include <cmath>

#include "config.h"
#include "mission/sequencer.h"

namespace fs::bench {

namespace {

class CountingSink : public fs::mission::RowSink {
 public:
  void row(const fs::mission::Row& r) override { judge_ += r.kind == fs::mission::RowKind::Judge ? 1 : 0; }
  int judge_ = 0;
};

constexpr int kMaxHolds = static_cast<int>(sizeof(MissionResult::holds) / sizeof(HoldWindow));

bool holdPhase(fs::mission::Phase p) {
  return p == fs::mission::Phase::DeepHold || p == fs::mission::Phase::ShallowHold;
}

}  // namespace

MissionResult flyMission(BenchPlant& plant, fs::control::DepthController& controller,
                         const MissionRules& rules) {
  using fs::mission::Phase;
  MissionResult result;
  const double dt = plant.physicsStepS();
  const int steps_per_tick = static_cast<int>(std::lround(rules.tick_s / dt));
  const double p_zero = plant.surfaceZeroMbar();
  plant.stepper().setSpeedHz(static_cast<uint32_t>(rules.stepper_speed_hz));
  plant.stepper().setAcceleration(static_cast<uint32_t>(rules.stepper_accel));
  plant.stepper().enableOutputs();
  while (plant.time() < rules.settle_before_go_s) plant.step(dt);

  fs::mission::Plan plan;
  plan.count = rules.profiles;
  plan.deep_bottom_m = static_cast<float>(rules.deep_bottom_m);
  plan.shallow_top_m = static_cast<float>(rules.shallow_top_m);
  plan.tolerance_m = static_cast<float>(rules.tolerance_m);
  plan.hold_s = static_cast<float>(rules.hold_s);
  plan.descent_timeout_s = static_cast<float>(rules.descent_timeout_s);
  plan.ascent_timeout_s = static_cast<float>(rules.ascent_timeout_s);
  plan.float_length_m = static_cast<float>(config::FLOAT_LENGTH_M);
  plan.capture_m = static_cast<float>(rules.capture_m);
  fs::mission::Sequencer seq;
  CountingSink sink;
  const double go_s = plant.time();
  seq.start(plan, static_cast<uint32_t>(std::lround(go_s * 1000.0)));
  const uint32_t contacts_before = plant.iceContacts();
  const double travel_before = plant.pistonTravelMm();
  int32_t commanded = plant.stepper().position();
  float last_target = -1.0f;
  float last_valid_bottom = static_cast<float>(plant.bottomDepth());
  // The current hold window, on the true depth of the judged reference point.
  double sum_sq = 0.0;
  double max_err = 0.0;
  int samples = 0;
  bool true_ok = true;
  Phase prev = seq.phase();
  const int32_t threshold =
      static_cast<int32_t>(rules.min_retarget_frac * static_cast<float>(config::MOTOR_USABLE_STEPS));

  while (!seq.finished() &&
         plant.time() - go_s < 2.0 * rules.profiles * (rules.descent_timeout_s + rules.ascent_timeout_s)) {
    float mbar = 0.0f;
    float temp = 0.0f;
    fs::mission::Sample s;
    s.valid = plant.pressure().read(mbar, temp);
    if (s.valid) {
      s.pressure_kpa = mbar / 10.0f;
      s.sensor_m =
          static_cast<float>((mbar - p_zero) * 100.0 / (config::WATER_DENSITY_FRESH * config::GRAVITY));
      s.top_m = s.sensor_m - static_cast<float>(config::FLOAT_TOP_TO_SENSOR_M);
      s.bottom_m = s.sensor_m + static_cast<float>(config::SENSOR_TO_BOTTOM_M);
      last_valid_bottom = s.bottom_m;
    }
    const float u_actual = config::motorPosToU(plant.stepper().position());
    s.syringe_u = u_actual;
    const uint32_t now_ms = static_cast<uint32_t>(std::lround(plant.time() * 1000.0));
    const fs::mission::Command cmd = seq.tick(now_ms, s, sink);
    const Phase phase = seq.phase();

    // Hold bookkeeping. Leaving a hold phase: completed (or timed out) -> record the window; fell out
    // of the band -> the sequencer searches again and the window restarts.
    if (holdPhase(prev) && phase != prev) {
      const bool was_deep = prev == Phase::DeepHold;
      // A finished shallow hold has already moved the sequencer on to the next profile.
      const int profile = (!was_deep && phase == Phase::Descent) ? seq.profile() - 1 : seq.profile();
      const fs::mission::HoldOutcome o = was_deep ? seq.deepOutcome(profile) : seq.shallowOutcome(profile);
      const bool fell_out = (was_deep && phase == Phase::Descent) || (!was_deep && phase == Phase::Ascent);
      if (!fell_out && result.hold_count < kMaxHolds &&
          (o == fs::mission::HoldOutcome::Held || o == fs::mission::HoldOutcome::HoldIncomplete)) {
        HoldWindow& h = result.holds[result.hold_count++];
        h.completed = o == fs::mission::HoldOutcome::Held;
        h.rms_m = samples ? std::sqrt(sum_sq / samples) : 0.0;
        h.max_m = max_err;
        h.true_in_band = true_ok;
      }
      sum_sq = 0.0;
      max_err = 0.0;
      samples = 0;
      true_ok = true;
    }
    if ((prev == Phase::Descent || prev == Phase::Ascent) && !holdPhase(phase) && phase != prev &&
        result.hold_count < kMaxHolds) {
      result.holds[result.hold_count++] = HoldWindow{};  // timed out without a hold
    }
    prev = phase;
    if (phase == Phase::SurfaceWait || seq.finished()) break;
    if (!cmd.control) continue;

    fs::control::ControlInput in;
    in.now_s = static_cast<float>(plant.time());
    in.depth_valid = s.valid;
    in.depth_bottom_m = s.valid ? s.bottom_m : last_valid_bottom;
    in.target_bottom_m = cmd.target_bottom_m;
    in.u_actual = u_actual;
    if (cmd.target_bottom_m != last_target) {
      controller.reset(in);
      last_target = cmd.target_bottom_m;
    }
    const float u = controller.update(in);
    const int32_t pos = config::uToMotorPos(u);
    if (std::abs(pos - commanded) >= threshold || u <= 0.0f || u >= 1.0f) {
      commanded = pos;
      plant.stepper().moveTo(pos);
    }
    if (rules.trace != nullptr) {
      std::fprintf(rules.trace, "%.2f,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,0,0,0,0,0\n", plant.time(),
                   static_cast<int>(phase), plant.bottomDepth(), in.depth_bottom_m, plant.velocity(), u,
                   plant.trueU(), u_actual, plant.neutralU(plant.topDepth()));
    }
    for (int i = 0; i < steps_per_tick; ++i) plant.step(dt);

    if (holdPhase(phase)) {
      const bool deep = phase == Phase::DeepHold;
      const double err =
          deep ? plant.bottomDepth() - rules.deep_bottom_m : plant.topDepth() - rules.shallow_top_m;
      sum_sq += err * err;
      max_err = std::fmax(max_err, std::fabs(err));
      ++samples;
      if (std::fabs(err) > rules.tolerance_m) true_ok = false;
    }
  }
  bool all = result.hold_count == 2 * rules.profiles;
  for (int i = 0; i < result.hold_count; ++i)
    all = all && result.holds[i].completed && result.holds[i].true_in_band;
  result.mission_time_s = plant.time() - go_s;
  result.contacts = plant.iceContacts() - contacts_before;
  result.piston_travel_mm = plant.pistonTravelMm() - travel_before;
  result.min_top_m = plant.minTopAfterDive();
  result.pass = all && result.contacts == 0;
  return result;
}

}  // namespace fs::bench
