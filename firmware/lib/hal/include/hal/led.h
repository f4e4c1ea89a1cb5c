// Status LEDs. Patterns (blink periods) are decided by the core from the time; adapters only set
// the output.
#pragma once

#include <cstdint>

namespace fs::hal {

class RgbLed {  // ESPA: common-cathode RGB on LEDC
 public:
  virtual ~RgbLed() = default;
  virtual void set(uint8_t r, uint8_t g, uint8_t b) = 0;
};

class StatusLed {  // ESPB: built-in LED
 public:
  virtual ~StatusLed() = default;
  virtual void set(bool on) = 0;
};

}  // namespace fs::hal
