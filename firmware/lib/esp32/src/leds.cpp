#include "board/leds.h"

#include <Arduino.h>

#include "config.h"

namespace fs::board {

namespace {
constexpr uint32_t kPwmHz = 5000;
constexpr uint8_t kPwmBits = 8;
constexpr uint8_t kPins[3] = {config::PIN_LED_R, config::PIN_LED_G, config::PIN_LED_B};

// Core 3.x addresses LEDC by pin (ledcSetup/ledcAttachPin are gone); core 2.x by channel.
void pwmAttach(uint8_t index) {
#if ESP_ARDUINO_VERSION_MAJOR >= 3
  ledcAttach(kPins[index], kPwmHz, kPwmBits);
#else
  ledcSetup(index, kPwmHz, kPwmBits);
  ledcAttachPin(kPins[index], index);
#endif
}

void pwmWrite(uint8_t index, uint8_t duty) {
#if ESP_ARDUINO_VERSION_MAJOR >= 3
  ledcWrite(kPins[index], duty);
#else
  ledcWrite(index, duty);
#endif
}
}  // namespace

void LedcRgbLed::begin() {
  for (uint8_t i = 0; i < 3; ++i) {
    pwmAttach(i);
    pwmWrite(i, 0);
  }
}

void LedcRgbLed::set(uint8_t r, uint8_t g, uint8_t b) {
  pwmWrite(0, r);  // common cathode: duty = brightness
  pwmWrite(1, g);
  pwmWrite(2, b);
}

void GpioStatusLed::begin() {
  pinMode(config::PIN_ESPB_LED, OUTPUT);
  digitalWrite(config::PIN_ESPB_LED, LOW);
}

void GpioStatusLed::set(bool on) {
  digitalWrite(config::PIN_ESPB_LED, on ? HIGH : LOW);
}

}  // namespace fs::board
