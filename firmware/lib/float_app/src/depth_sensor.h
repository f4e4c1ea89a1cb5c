// Bar02 pressure -> depths. The surface zero is the average pressure of the first second after
// boot (the float is on deck or at the surface then; after a reset under water the boot restores
// the stored one instead, boot_state.h); depth of the port = (P - P0) / (rho g), with rho the water
// density the team entered (CASCADE_SET water_kg_m3; fresh water 995-999 kg/m^3 at 20-30 C).
// The zero is taken with the port already port_depth_at_zero_m below the waterline (the float floats
// in the hole, config.h PORT_DEPTH_AT_ZERO_M), so that depth is added back. Top and bottom depths
// follow from the float's geometry (config.h defaults, set at runtime with CASCADE_SET).
#pragma once

#include <cstdint>

#include "config.h"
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

  struct Geometry {
    float port_below_top_m;
    float port_to_bottom_m;
    float port_depth_at_zero_m;
    float water_kg_m3 = static_cast<float>(config::WATER_DENSITY_FRESH);
  };
  void setGeometry(const Geometry& g) { geometry_ = g; }
  const Geometry& geometry() const { return geometry_; }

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
  Geometry geometry_{static_cast<float>(config::FLOAT_TOP_TO_SENSOR_M),
                     static_cast<float>(config::SENSOR_TO_BOTTOM_M),
                     static_cast<float>(config::PORT_DEPTH_AT_ZERO_M)};
  bool sampled_ = false;
  uint32_t last_sample_ms_ = 0;
};

}  // namespace fs::espa
