#include "board/serial_console.h"

#include <Arduino.h>

namespace fs::board {

namespace {
constexpr size_t kRxBuffer = 1024;  // a burst of station commands while the app is busy
constexpr size_t kTxBuffer = 2048;  // a LISTENING replay line burst
}  // namespace

void SerialConsole::begin(uint32_t baud) {
  Serial.setRxBufferSize(kRxBuffer);
  Serial.setTxBufferSize(kTxBuffer);
  Serial.begin(baud);
}

size_t SerialConsole::read(char* buf, size_t cap) {
  const int waiting = Serial.available();
  if (waiting <= 0 || cap == 0) return 0;
  const size_t n = static_cast<size_t>(waiting) < cap ? static_cast<size_t>(waiting) : cap;
  return Serial.read(reinterpret_cast<uint8_t*>(buf), n);
}

void SerialConsole::write(const char* data, size_t len) {
  Serial.write(reinterpret_cast<const uint8_t*>(data), len);
}

}  // namespace fs::board
