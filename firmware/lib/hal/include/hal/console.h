// A byte stream to a person or the station: USB serial on the boards, pty/TCP in float-sim.
#pragma once

#include <cstddef>

namespace fs::hal {

class Console {
 public:
  virtual ~Console() = default;
  // Non-blocking: copies up to `cap` received bytes into `buf`, returns how many (0 when none).
  virtual size_t read(char* buf, size_t cap) = 0;
  virtual void write(const char* data, size_t len) = 0;
};

}  // namespace fs::hal
