#include "sensor_watch.h"

#include "config.h"

namespace fs::espa {

void SensorWatch::updateDepth(uint32_t now_ms, const DepthReading& d, SensorEvents& ev) {
  if (sampled_ && d.at_ms == last_at_ms_) return;  // judge each Bar02 sample once
  sampled_ = true;
  last_at_ms_ = d.at_ms;

  const char* fault = "";
  if (!d.valid) {
    if (!invalid_run_) invalid_since_ms_ = now_ms;
    invalid_run_ = true;
    if (now_ms - invalid_since_ms_ >= kInvalidMs) fault = "bar02_invalid";
  } else {
    invalid_run_ = false;
    if (!have_value_ || d.pressure_kpa != same_kpa_) {
      have_value_ = true;
      same_kpa_ = d.pressure_kpa;
      same_since_ms_ = now_ms;
    }
    if (now_ms - same_since_ms_ >= kStuckMs) fault = "bar02_stuck";
  }
  const bool healthy = d.valid && now_ms == same_since_ms_;  // a fresh, different value
  if (*fault != '\0') {
    healthy_run_ = false;
    if (depth_trusted_) {
      depth_trusted_ = false;
      depth_fault_ = fault;
      untrusted_since_ms_ = now_ms;
      ev.depth_lost = true;
    }
    return;
  }
  if (depth_trusted_) return;
  if (!d.valid) {
    healthy_run_ = false;
    return;
  }
  if (healthy && !healthy_run_) {
    healthy_run_ = true;
    healthy_since_ms_ = now_ms;
  }
  if (healthy_run_ && now_ms - healthy_since_ms_ >= kRecoverMs) {
    depth_trusted_ = true;
    depth_fault_ = "";
    healthy_run_ = false;
    ev.depth_back = true;
  }
}

SensorEvents SensorWatch::update(uint32_t now_ms, const DepthReading& depth, int tof_misses,
                                 uint16_t battery_mv) {
  SensorEvents ev;
  updateDepth(now_ms, depth, ev);

  if (!tof_lost_ && tof_misses >= kTofLostReads) {
    tof_lost_ = true;
    ev.tof_lost = true;
  } else if (tof_lost_ && tof_misses == 0) {
    tof_lost_ = false;
    ev.tof_back = true;
  }

  if (!battery_low_ && battery_mv != 0) {
    if (battery_mv < config::BATT_THRESH_MV) {
      if (!low_run_) low_since_ms_ = now_ms;
      low_run_ = true;
      if (now_ms - low_since_ms_ >= kBatteryLowMs) {
        battery_low_ = true;
        battery_low_mv_ = battery_mv;
        ev.battery_low = true;
      }
    } else {
      low_run_ = false;
    }
  }
  return ev;
}

}  // namespace fs::espa
