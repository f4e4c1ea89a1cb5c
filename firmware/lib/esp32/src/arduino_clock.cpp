#include "board/arduino_clock.h"

#include <Arduino.h>

namespace fs::board {

uint32_t ArduinoClock::nowMs() const {
  return static_cast<uint32_t>(millis());
}

}  // namespace fs::board
