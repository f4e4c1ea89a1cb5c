// The ESP-NOW link to the one configured peer. Non-blocking: `send` queues a frame and the MAC-level
// delivery result is reported later by `sendResult` (ESP-NOW's send callback); `receive` pops frames
// that the receive callback queued. Only frames from the configured peer reach the core.
#pragma once

#include <cstddef>
#include <cstdint>

namespace fs::hal {

enum class SendResult : uint8_t { Idle, Pending, Delivered, Failed };

class Radio {
 public:
  virtual ~Radio() = default;
  // Queues one frame (<= 250 bytes). false: not queued (radio down, queue full); no result follows.
  virtual bool send(const uint8_t* data, size_t len) = 0;
  // Result of the last queued frame: Pending until the callback reports, then Delivered or Failed.
  virtual SendResult sendResult() const = 0;
  // Pops the oldest received frame into `buf` and returns its length, 0 when none is waiting.
  virtual size_t receive(uint8_t* buf, size_t cap) = 0;
  // RSSI (dBm) of the last frame received from the peer, 0 before any.
  virtual int8_t lastRssi() const = 0;
};

}  // namespace fs::hal
