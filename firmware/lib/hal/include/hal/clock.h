// Monotonic time for the applications. Everything in the core is ticked with `nowMs()`; nothing
// sleeps.
#pragma once

#include <cstdint>

namespace fs::hal {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual uint32_t nowMs() const = 0;  // wraps after ~49 days; compare with unsigned differences
};

}  // namespace fs::hal
