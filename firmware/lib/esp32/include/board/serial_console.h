// hal::Console on the USB serial port (UART0 behind the board's USB bridge).
#pragma once

#include <cstdint>

#include "hal/console.h"

namespace fs::board {

class SerialConsole : public hal::Console {
 public:
  // Sets the buffer sizes (only possible before Serial.begin) and opens the port.
  void begin(uint32_t baud);
  size_t read(char* buf, size_t cap) override;
  // Protocol lines must not be cut, so this waits when the 2 KB TX buffer is full (≈ 180 ms of
  // output at 115200 baud) instead of dropping bytes.
  void write(const char* data, size_t len) override;
};

}  // namespace fs::board
