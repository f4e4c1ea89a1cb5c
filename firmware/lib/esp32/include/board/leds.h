// ESPA's common-cathode RGB LED on LEDC PWM and ESPB's built-in LED on a GPIO.
#pragma once

#include <cstdint>

#include "hal/led.h"

namespace fs::board {

class LedcRgbLed : public hal::RgbLed {
 public:
  void begin();  // pins from config.h, 5 kHz, 8-bit duty
  void set(uint8_t r, uint8_t g, uint8_t b) override;
};

class GpioStatusLed : public hal::StatusLed {
 public:
  void begin();  // config::PIN_ESPB_LED
  void set(bool on) override;
};

}  // namespace fs::board
