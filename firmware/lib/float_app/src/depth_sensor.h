// Bar02 pressure -> depths. The surface zero is the average pressure of the first second after
// boot (the float is on deck or at the surface then; after a reset under water the boot restores
// the stored one instead, boot_state.h); depth of the port = (P - P0) / (rho g).
// Top and bottom depths follow from the geometry in config.h.
#pragma once

#include <cstdint>

#include "hal/sensors.h"

namespace fs::espa {

struct DepthReading {
  bool valid = false;
  float pressure_kpa = 0;  // absolute
  float sensor_m = 0;      // pressure port below the surface zero
  float top_m = 0;
  float bottom_m = 0;
  uint32_t at_ms = 0;
};

class DepthSensor {
 public:
  explicit DepthSensor(hal::PressureSensor& sensor) : sensor_(sensor) {}

  static constexpr uint32_t kZeroingMs = 1000;
  static constexpr uint32_t kPeriodMs = 50;
  static constexpr float kDefaultZeroMbar = 1013.25f;

  void beginZeroing(uint32_t now_ms);
  bool zeroing() const { return zeroing_; }
  // Samples at most every kPeriodMs; returns the latest reading.
  const DepthReading& update(uint32_t now_ms);
  const DepthReading& latest() const { return latest_; }
  float zeroMbar() const { return zero_mbar_; }
  bool zeroFromDefault() const { return zero_default_; }
  // After a reset under water the zero measured at boot is wrong: use the stored surface zero.
  void useZero(float mbar) {
    zero_mbar_ = mbar;
    zero_default_ = false;
  }

 private:
  hal::PressureSensor& sensor_;
  DepthReading latest_;
  bool zeroing_ = false;
  bool zero_default_ = true;
  uint32_t zero_start_ms_ = 0;
  double zero_sum_ = 0;
  uint32_t zero_count_ = 0;
  float zero_mbar_ = kDefaultZeroMbar;
  bool sampled_ = false;
  uint32_t last_sample_ms_ = 0;
};

}  // namespace fs::espa
