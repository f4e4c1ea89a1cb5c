// A committed command's execution, ticked until it finishes. Jobs never block.
#pragma once

#include <cstdint>

#include "float_common.h"
#include "led_state.h"

namespace fs::espa {

class Job {
 public:
  virtual ~Job() = default;
  virtual const char* name() const = 0;
  virtual void start(const CommandFrame& cmd, uint32_t now_ms) = 0;
  virtual bool tick(uint32_t now_ms) = 0;   // true when finished
  virtual void abort(uint32_t now_ms) = 0;  // STOP: end at once, leave the hardware safe
  virtual LEDState led() const = 0;         // what ESPA's LED shows while it runs
};

}  // namespace fs::espa
