// hal::RangeSensor on the stm32duino VL53L7CX driver (the syringe's TOF, I2C 0x29).
//
// init_sensor() retries forever when nothing ACKs on the bus, so begin() probes the address first.
// Reading a frame moves several hundred bytes over I2C, so a task of its own polls the sensor and
// publishes each frame's aggregated distance; readMm() never touches the bus.
#pragma once

#include <freertos/FreeRTOS.h>
#include <freertos/task.h>
#include <vl53l7cx_class.h>

#include <cstdint>

#include "hal/sensors.h"

namespace fs::board {

class Vl53l7cxRange : public hal::RangeSensor {
 public:
  Vl53l7cxRange();
  // Call after Wire.begin(). Probes 0x29 (LPn raised first), uploads the sensor firmware (boot
  // only: hundreds of ms to seconds), 4x4 at 15 Hz, starts ranging and the polling task.
  // false: absent or failed; readMm() then always returns false.
  bool begin();
  bool present() const { return running_; }

  // true once per new frame with at least one valid central zone: the minimum of the central zones
  // (mask 0x0660) with status 5 or 9, minus the 6 mm raw offset (floored at 0). false when no new
  // valid frame arrived since the last call, or the newest is older than two frame periods (so the
  // first read after a pause never returns a stale distance).
  bool readMm(uint16_t& distance_mm) override;

 private:
  static void taskEntry(void* self);
  void pollForever();

  VL53L7CX sensor_;
  VL53L7CX_ResultsData results_;  // 1.3 KB: a member, never on a task stack
  TaskHandle_t task_ = nullptr;
  bool running_ = false;

  portMUX_TYPE lock_ = portMUX_INITIALIZER_UNLOCKED;
  uint16_t distance_mm_ = 0;  // guarded by lock_
  uint32_t frame_seq_ = 0;    // guarded by lock_; bumped per valid frame
  uint32_t frame_ms_ = 0;     // guarded by lock_; millis() of that frame
  uint32_t read_seq_ = 0;     // consumer side (loop task only)
};

}  // namespace fs::board
