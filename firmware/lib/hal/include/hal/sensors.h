// Sensors, each behind the smallest interface the core needs. A read returns false when the value is
// missing or invalid; the core decides what that means.
#pragma once

#include <cstdint>

namespace fs::hal {

// Bar02 (MS5837-02BA). Absolute pressure in mbar and temperature in degrees C of the latest
// conversion.
class PressureSensor {
 public:
  virtual ~PressureSensor() = default;
  virtual bool read(float& pressure_mbar, float& temperature_c) = 0;
};

// VL53L7CX: aggregated minimum distance of the central zones, raw offset already removed.
class RangeSensor {
 public:
  virtual ~RangeSensor() = default;
  virtual bool readMm(uint16_t& distance_mm) = 0;
};

// INA219 on the battery's positive lead: the battery voltage and the current the whole float draws
// from it (boards, radio, stepper; docs/power.md).
class Battery {
 public:
  virtual ~Battery() = default;
  virtual bool readMillivolts(uint16_t& mv) = 0;
  // Current out of the battery in mA (positive while the float draws power).
  virtual bool readMilliamps(float& ma) = 0;
};

}  // namespace fs::hal
