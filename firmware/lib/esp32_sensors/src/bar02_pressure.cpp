#include "board/bar02_pressure.h"

#include <Arduino.h>
#include <Wire.h>

#include "config.h"

namespace fs::board {

namespace {
constexpr int kInitAttempts = 3;
constexpr float kSurfaceMinMbar = 300.0f;  // plausible atmospheric pressure at boot
constexpr float kSurfaceMaxMbar = 1200.0f;
// Any sample outside this is an I2C failure or a wrong model: 02BA reads 0..2 bar absolute.
constexpr float kValidMinMbar = 300.0f;
constexpr float kValidMaxMbar = 2600.0f;
constexpr float kValidMinC = -20.0f;
constexpr float kValidMaxC = 85.0f;
constexpr uint32_t kMaxAgeMs = 250;  // ~5 conversions; older means the task is stuck or failing
constexpr uint32_t kTaskStack = 3072;
constexpr UBaseType_t kTaskPriority = 1;  // same as loop(): time-sliced, and read() sleeps in delay()
constexpr BaseType_t kTaskCore = 1;       // the application core; WiFi runs on core 0
constexpr uint32_t kPauseMs = 10;

bool plausible(float p, float t) {
  return p >= kValidMinMbar && p <= kValidMaxMbar && t >= kValidMinC && t <= kValidMaxC;
}
}  // namespace

bool Bar02Pressure::begin() {
  bool initialised = false;
  for (int attempt = 0; attempt < kInitAttempts && !initialised; ++attempt) {
    initialised =
        sensor_.init();  // default bus = Wire; also compiles on releases whose init() has no argument
    if (!initialised) delay(100);  // boot only: the application loop is not running yet
  }
  if (initialised) {
    sensor_.setModel(MS5837::MS5837_02BA);
    sensor_.setFluidDensity(static_cast<float>(config::WATER_DENSITY_FRESH));
    sensor_.read();
    boot_pressure_mbar_ = sensor_.pressure();
    healthy_ = boot_pressure_mbar_ >= kSurfaceMinMbar && boot_pressure_mbar_ <= kSurfaceMaxMbar;
  }
  if (task_ == nullptr) {
    xTaskCreatePinnedToCore(&Bar02Pressure::taskEntry, "bar02", kTaskStack, this, kTaskPriority, &task_,
                            kTaskCore);
  }
  return healthy_;
}

bool Bar02Pressure::read(float& pressure_mbar, float& temperature_c) {
  portENTER_CRITICAL(&lock_);
  const bool have = have_sample_;
  const float p = pressure_mbar_;
  const float t = temperature_c_;
  const uint32_t at = sample_ms_;
  portEXIT_CRITICAL(&lock_);
  if (!have || static_cast<uint32_t>(millis()) - at > kMaxAgeMs) return false;
  pressure_mbar = p;
  temperature_c = t;
  return true;
}

void Bar02Pressure::taskEntry(void* self) {
  static_cast<Bar02Pressure*>(self)->sampleForever();
}

void Bar02Pressure::sampleForever() {
  for (;;) {
    sensor_.read();  // ~40 ms, sleeping in delay() between the two conversions
    const float p = sensor_.pressure();
    const float t = sensor_.temperature();
    if (plausible(p, t)) {
      const uint32_t now = static_cast<uint32_t>(millis());
      portENTER_CRITICAL(&lock_);
      pressure_mbar_ = p;
      temperature_c_ = t;
      sample_ms_ = now;
      have_sample_ = true;
      portEXIT_CRITICAL(&lock_);
    }
    vTaskDelay(pdMS_TO_TICKS(kPauseMs));
  }
}

}  // namespace fs::board
