// ESPB's application: USB serial lines <-> ESP-NOW frames, with a cached STATUS driven only by
// ESPA's messages. Stateless about commands: it never assumes completion or acceptance.
#pragma once

#include <cstdint>

#include "hal/console.h"
#include "hal/led.h"
#include "hal/radio.h"

namespace fs::espb {

struct BridgeHardware {
  hal::Radio& radio;
  hal::Console& usb;
  hal::StatusLed& led;
};

class BridgeApp {
 public:
  explicit BridgeApp(const BridgeHardware& hw);
  ~BridgeApp();
  BridgeApp(const BridgeApp&) = delete;
  BridgeApp& operator=(const BridgeApp&) = delete;

  void begin(uint32_t now_ms);
  void tick(uint32_t now_ms);

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace fs::espb
