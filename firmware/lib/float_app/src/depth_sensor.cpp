#include "depth_sensor.h"

#include "config.h"

namespace fs::espa {
namespace {
// Plausible absolute pressures for a Bar02 in a pool (wrong model constants read 10-20x high).
constexpr float kMinMbar = 300.0f;
constexpr float kMaxMbar = 2100.0f;
}  // namespace

void DepthSensor::beginZeroing(uint32_t now_ms) {
  zeroing_ = true;
  zero_start_ms_ = now_ms;
  zero_sum_ = 0;
  zero_count_ = 0;
}

const DepthReading& DepthSensor::update(uint32_t now_ms) {
  if (sampled_ && now_ms - last_sample_ms_ < kPeriodMs) return latest_;
  sampled_ = true;
  last_sample_ms_ = now_ms;
  float mbar = 0, temp_c = 0;
  const bool ok = sensor_.read(mbar, temp_c) && mbar >= kMinMbar && mbar <= kMaxMbar;
  if (zeroing_) {
    if (ok) {
      zero_sum_ += mbar;
      ++zero_count_;
    }
    if (now_ms - zero_start_ms_ >= kZeroingMs) {
      zeroing_ = false;
      if (zero_count_ > 0) {
        zero_mbar_ = static_cast<float>(zero_sum_ / zero_count_);
        zero_default_ = false;
      }
    }
  }
  DepthReading r;
  r.at_ms = now_ms;
  r.valid = ok;
  if (ok) {
    r.pressure_kpa = mbar / 10.0f;
    r.sensor_m = static_cast<float>((mbar - zero_mbar_) * 100.0 /
                                    (static_cast<double>(geometry_.water_kg_m3) * config::GRAVITY)) +
                 geometry_.port_depth_at_zero_m;
    r.top_m = r.sensor_m - geometry_.port_below_top_m;
    r.bottom_m = r.sensor_m + geometry_.port_to_bottom_m;
  } else {
    r.pressure_kpa = latest_.pressure_kpa;
    r.sensor_m = latest_.sensor_m;
    r.top_m = latest_.top_m;
    r.bottom_m = latest_.bottom_m;
  }
  latest_ = r;
  return latest_;
}

}  // namespace fs::espa
