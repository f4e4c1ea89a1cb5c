// hal::PressureSensor on the BlueRobotics Bar02 (MS5837-02BA).
//
// The library's read() blocks for about 40 ms (two conversions with delay(20)) and reports no I2C
// errors. To keep that off the 20 Hz control tick, a FreeRTOS task of its own calls read() in a loop
// and publishes each plausible sample under a spinlock; read() here only copies the latest sample and
// never touches the bus.
#pragma once

#include <MS5837.h>
#include <freertos/FreeRTOS.h>
#include <freertos/task.h>

#include <cstdint>

#include "hal/sensors.h"

namespace fs::board {

class Bar02Pressure : public hal::PressureSensor {
 public:
  // Call after Wire.begin(): init() (reset, PROM, CRC) with a few retries, then the model (after
  // init: at the library's HEAD init() overwrites it with its detection), fresh-water density and a
  // first conversion that must read 300-1200 mbar (the float is at the surface at boot; the 30BA
  // formulas on a 02BA read 10-20x high). Starts the sampling task either way; false = not usable.
  bool begin();
  bool healthy() const { return healthy_; }
  float bootPressureMbar() const { return boot_pressure_mbar_; }

  // Latest sample; false when none is younger than kMaxAgeMs (sensor gone, or implausible values).
  bool read(float& pressure_mbar, float& temperature_c) override;

 private:
  static void taskEntry(void* self);
  void sampleForever();

  MS5837 sensor_;
  TaskHandle_t task_ = nullptr;
  bool healthy_ = false;
  float boot_pressure_mbar_ = 0.0f;

  portMUX_TYPE lock_ = portMUX_INITIALIZER_UNLOCKED;
  float pressure_mbar_ = 0.0f;  // guarded by lock_
  float temperature_c_ = 0.0f;  // guarded by lock_
  uint32_t sample_ms_ = 0;      // guarded by lock_
  bool have_sample_ = false;    // guarded by lock_
};

}  // namespace fs::board
