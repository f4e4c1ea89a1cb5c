// hal::Clock on the Arduino core's millis().
#pragma once

#include "hal/clock.h"

namespace fs::board {

class ArduinoClock : public hal::Clock {
 public:
  uint32_t nowMs() const override;
};

}  // namespace fs::board
