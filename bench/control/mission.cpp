#include "mission.h"

#include <cmath>

#include "config.h"
#include "control/cascade_controller.h"

namespace fs::bench {

namespace {

struct Firmware {
  BenchPlant& plant;
  double p_zero_mbar;
  // Latest reading as the firmware would convert it (config density, surface zero).
  bool depthBottom(float& depth) {
    float mbar = 0.0f;
    float temp = 0.0f;
    if (!plant.pressure().read(mbar, temp)) return false;
    const double sensor = (mbar - p_zero_mbar) * 100.0 / (config::WATER_DENSITY_FRESH * config::GRAVITY);
    depth = static_cast<float>(sensor + config::SENSOR_TO_BOTTOM_M);
    return true;
  }
};

}  // namespace

MissionResult flyMission(BenchPlant& plant, fs::control::DepthController& controller,
                         const MissionRules& rules) {
  MissionResult result;
  const double dt = plant.physicsStepS();
  const int steps_per_tick = static_cast<int>(std::lround(rules.tick_s / dt));
  // Zeroed in air before deployment: the sensor's bias is the zeroing residual.
  Firmware fw{plant, plant.surfaceZeroMbar()};
  plant.stepper().setSpeedHz(static_cast<uint32_t>(rules.stepper_speed_hz));
  plant.stepper().setAcceleration(static_cast<uint32_t>(rules.stepper_accel));
  plant.stepper().enableOutputs();
  while (plant.time() < rules.settle_before_go_s) plant.step(dt);

  const double go_s = plant.time();
  const uint32_t contacts_before = plant.iceContacts();
  const double travel_before = plant.pistonTravelMm();
  int32_t commanded = plant.stepper().position();
  bool all_holds = true;

  for (int profile = 0; profile < rules.profiles; ++profile) {
    for (int leg = 0; leg < 2; ++leg) {
      const bool deep = leg == 0;
      const double target_bottom = deep ? rules.deep_bottom_m : rules.shallow_top_m + config::FLOAT_LENGTH_M;
      // The judged reference point: bottom for the deep hold, top for the shallow one; same offset.
      const double timeout = deep ? rules.descent_timeout_s : rules.ascent_timeout_s;
      const double start = plant.time();
      double in_band_since = -1.0;
      double sum_sq = 0.0;
      double max_err = 0.0;
      int samples = 0;
      bool true_ok = true;
      bool first = true;
      HoldWindow& hold = result.holds[result.hold_count++];
      float depth = 0.0f;
      float last_valid_depth = static_cast<float>(plant.bottomDepth());
      while (plant.time() - start < timeout) {
        const bool valid = fw.depthBottom(depth);
        if (valid) last_valid_depth = depth;
        fs::control::ControlInput in;
        in.now_s = static_cast<float>(plant.time());
        in.depth_bottom_m = valid ? depth : last_valid_depth;
        in.depth_valid = valid;
        in.target_bottom_m = static_cast<float>(target_bottom);
        in.u_actual = config::motorPosToU(plant.stepper().position());
        if (first) {
          controller.reset(in);
          first = false;
        }
        const float u = controller.update(in);
        const int32_t pos = config::uToMotorPos(u);
        const int32_t threshold =
            static_cast<int32_t>(rules.min_retarget_frac * static_cast<float>(config::MOTOR_USABLE_STEPS));
        if (std::abs(pos - commanded) >= threshold || (u <= 0.0f || u >= 1.0f)) {
          commanded = pos;
          plant.stepper().moveTo(pos);
        }
        if (rules.trace != nullptr) {
          const auto* cascade = dynamic_cast<const fs::control::CascadeController*>(&controller);
          std::fprintf(
              rules.trace, "%.2f,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%.3f\n",
              plant.time(), 2 * profile + leg, plant.bottomDepth(), depth, plant.velocity(), u, plant.trueU(),
              in.u_actual, plant.neutralU(plant.topDepth()), cascade ? cascade->estimator().neutral() : 0.0f,
              cascade ? cascade->estimator().velocity() : 0.0f, cascade ? cascade->velocityReference() : 0.0f,
              cascade ? cascade->supervisor().active() : 0,
              cascade ? cascade->supervisor().lastPredictedTopM() : 0.0f);
        }
        for (int i = 0; i < steps_per_tick; ++i) plant.step(dt);

        // Hold timer on the firmware's measured depth, continuous (no 5 s quantisation).
        const bool in_band = valid && std::fabs(depth - target_bottom) < rules.tolerance_m;
        if (!in_band) {
          in_band_since = -1.0;
          sum_sq = 0.0;
          max_err = 0.0;
          samples = 0;
          true_ok = true;
          continue;
        }
        if (in_band_since < 0.0) {
          if (std::fabs(depth - target_bottom) >= rules.capture_m) continue;
          in_band_since = plant.time();
        }
        const double err = plant.bottomDepth() - target_bottom;
        sum_sq += err * err;
        max_err = std::fmax(max_err, std::fabs(err));
        ++samples;
        if (std::fabs(err) >= rules.tolerance_m) true_ok = false;
        if (plant.time() - in_band_since >= rules.hold_s) {
          hold.completed = true;
          hold.rms_m = std::sqrt(sum_sq / samples);
          hold.max_m = max_err;
          hold.true_in_band = true_ok;
          break;
        }
      }
      if (!hold.completed || !hold.true_in_band) all_holds = false;
    }
  }
  result.mission_time_s = plant.time() - go_s;
  result.contacts = plant.iceContacts() - contacts_before;
  result.piston_travel_mm = plant.pistonTravelMm() - travel_before;
  result.min_top_m = plant.minTopAfterDive();
  result.pass = all_holds && result.contacts == 0;
  return result;
}

}  // namespace fs::bench
