#include "board/vl53l7cx_range.h"

#include <Arduino.h>
#include <Wire.h>

#include "board/vl53l7cx_frame.h"
#include "config.h"

namespace fs::board {

namespace {
constexpr uint8_t kRangingHz = 15;  // 4x4 allows 1..60 Hz; 15 Hz as the reference
constexpr uint32_t kTaskStack = 3072;
constexpr UBaseType_t kTaskPriority = 1;
constexpr BaseType_t kTaskCore = 1;
constexpr uint32_t kPollMs = 5;  // check_data_ready is one short transaction
constexpr uint32_t kMaxFrameAgeMs = 2 * 1000 / kRangingHz;
}  // namespace

Vl53l7cxRange::Vl53l7cxRange() : sensor_(&Wire, config::PIN_TOF_LPN), results_{} {}

bool Vl53l7cxRange::begin() {
  sensor_.begin();  // configures LPn as an output, driven LOW (I2C interface off)
  digitalWrite(config::PIN_TOF_LPN, HIGH);
  delay(10);  // boot only
  Wire.beginTransmission(config::I2C_ADDR_TOF);
  if (Wire.endTransmission() != 0) return false;  // absent: init_sensor() would hang forever

  if (sensor_.init_sensor() != VL53L7CX_STATUS_OK) return false;
  // Resolution first: it resets the frequency limits.
  if (sensor_.vl53l7cx_set_resolution(VL53L7CX_RESOLUTION_4X4) != VL53L7CX_STATUS_OK) return false;
  if (sensor_.vl53l7cx_set_ranging_frequency_hz(kRangingHz) != VL53L7CX_STATUS_OK) return false;
  if (sensor_.vl53l7cx_start_ranging() != VL53L7CX_STATUS_OK) return false;
  running_ = true;
  if (task_ == nullptr) {
    xTaskCreatePinnedToCore(&Vl53l7cxRange::taskEntry, "tof", kTaskStack, this, kTaskPriority, &task_,
                            kTaskCore);
  }
  return true;
}

bool Vl53l7cxRange::readMm(uint16_t& distance_mm) {
  if (!running_) return false;
  portENTER_CRITICAL(&lock_);
  const uint32_t seq = frame_seq_;
  const uint16_t mm = distance_mm_;
  const uint32_t at = frame_ms_;
  portEXIT_CRITICAL(&lock_);
  if (seq == read_seq_) return false;
  read_seq_ = seq;
  if (static_cast<uint32_t>(millis()) - at > kMaxFrameAgeMs) return false;
  distance_mm = mm;
  return true;
}

void Vl53l7cxRange::taskEntry(void* self) {
  static_cast<Vl53l7cxRange*>(self)->pollForever();
}

void Vl53l7cxRange::pollForever() {
  for (;;) {
    uint8_t ready = 0;
    if (sensor_.vl53l7cx_check_data_ready(&ready) == VL53L7CX_STATUS_OK && ready != 0 &&
        sensor_.vl53l7cx_get_ranging_data(&results_) == VL53L7CX_STATUS_OK) {
      uint16_t mm = 0;
      if (centralMinimumMm(results_, config::TOF_ZONE_MASK, config::TOF_RAW_OFFSET_MM, mm)) {
        const uint32_t now = static_cast<uint32_t>(millis());
        portENTER_CRITICAL(&lock_);
        distance_mm_ = mm;
        frame_ms_ = now;
        ++frame_seq_;
        portEXIT_CRITICAL(&lock_);
      }
    }
    vTaskDelay(pdMS_TO_TICKS(kPollMs));
  }
}

}  // namespace fs::board
