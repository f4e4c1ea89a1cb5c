// Sensor health, judged from what ESPA reads every tick (docs/physics.md 5.5: on stale or invalid depth
// the safe direction under ice is down). Pure logic; the app reports each transition once and the
// mission answers it (mission_job.h):
//   Bar02 invalid  reads failing or outside the plausible range for kInvalidMs
//   Bar02 stuck    the very same pressure for kStuckMs (real conversions always carry noise)
//   depth trusted again after kRecoverMs of healthy, changing readings
//   TOF lost       kTofLostReads failed reads in a row while the syringe moves (the guard is blind)
//   battery low    below BATT_THRESH_MV for kBatteryLowMs (a motor's brief sag does not count);
//                  latched until the next boot: a battery does not recover under load
#pragma once

#include <cstdint>

#include "depth_sensor.h"

namespace fs::espa {

struct SensorEvents {
  bool depth_lost = false;
  bool depth_back = false;
  bool tof_lost = false;
  bool tof_back = false;
  bool battery_low = false;
  bool any() const { return depth_lost || depth_back || tof_lost || tof_back || battery_low; }
};

class SensorWatch {
 public:
  static constexpr uint32_t kInvalidMs = 1000;
  static constexpr uint32_t kStuckMs = 1000;  // 20 samples; every second of it the float flies blind
  static constexpr uint32_t kRecoverMs = 5000;
  static constexpr int kTofLostReads = 20;  // 1 s of the 50 ms guard cadence
  static constexpr uint32_t kBatteryLowMs = 30000;

  // `tof_misses`: failed TOF reads in a row while active (Motion::tofMisses); `battery_mv` 0 = unread.
  SensorEvents update(uint32_t now_ms, const DepthReading& depth, int tof_misses, uint16_t battery_mv);

  bool depthTrusted() const { return depth_trusted_; }
  // "bar02_invalid" or "bar02_stuck" while the depth is not trusted, else "".
  const char* depthFault() const { return depth_fault_; }
  uint32_t depthUntrustedMs(uint32_t now_ms) const {
    return depth_trusted_ ? 0 : now_ms - untrusted_since_ms_;
  }
  bool tofLost() const { return tof_lost_; }
  bool batteryLow() const { return battery_low_; }
  uint16_t batteryLowMv() const { return battery_low_mv_; }

 private:
  void updateDepth(uint32_t now_ms, const DepthReading& d, SensorEvents& ev);

  bool sampled_ = false;
  uint32_t last_at_ms_ = 0;
  bool depth_trusted_ = true;
  const char* depth_fault_ = "";
  uint32_t untrusted_since_ms_ = 0;
  bool invalid_run_ = false;
  uint32_t invalid_since_ms_ = 0;
  bool have_value_ = false;
  float same_kpa_ = 0;
  uint32_t same_since_ms_ = 0;
  bool healthy_run_ = false;
  uint32_t healthy_since_ms_ = 0;

  bool tof_lost_ = false;

  bool low_run_ = false;
  uint32_t low_since_ms_ = 0;
  bool battery_low_ = false;
  uint16_t battery_low_mv_ = 0;
};

}  // namespace fs::espa
