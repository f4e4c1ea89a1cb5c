// espA_manual_keyboard: bench firmware to move the syringe motor from a serial terminal, without
// homing. The logic is lib/manual_keyboard (tested on the host); this only wires the board.
#include <Arduino.h>
#include <Wire.h>

#include <cstring>

#include "board/fas_stepper.h"
#include "board/serial_console.h"
#include "board/vl53l7cx_range.h"
#include "config.h"
#include "manual_keyboard/manual_keyboard.h"

namespace {
constexpr uint32_t kI2cRunHz = 400000;

fs::board::SerialConsole s_console;
fs::board::FasStepper s_stepper;
fs::board::Vl53l7cxRange s_range;
fs::bench::ManualKeyboard* s_keyboard = nullptr;

void say(const char* text) {
  s_console.write(text, std::strlen(text));
}
}  // namespace

void setup() {
  s_console.begin(fs::config::SERIAL_BAUD);
  Wire.begin(fs::config::PIN_I2C_SDA, fs::config::PIN_I2C_SCL, kI2cRunHz);
  if (!s_stepper.begin()) say("stepper: no step generator for the STEP pin; motion disabled\n");
  if (!s_range.begin()) say("tof: VL53L7CX not found at 0x29; 't' will report no reading\n");
  static fs::bench::ManualKeyboard keyboard(s_console, s_stepper, s_range);
  s_keyboard = &keyboard;
  keyboard.begin(static_cast<uint32_t>(millis()));
}

void loop() {
  s_keyboard->tick(static_cast<uint32_t>(millis()));
}
