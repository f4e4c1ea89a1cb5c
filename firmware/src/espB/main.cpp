// ESPB, the station bridge: USB serial and ESP-NOW wired into the portable BridgeApp.
#include <Arduino.h>

#include <cstring>

#include "board/espnow_radio.h"
#include "board/leds.h"
#include "board/serial_console.h"
#include "bridge/bridge_app.h"
#include "config.h"

namespace {
fs::board::SerialConsole s_usb;
fs::board::EspNowRadio s_radio(fs::config::MAC_ESPA);
fs::board::GpioStatusLed s_led;
fs::espb::BridgeApp* s_app = nullptr;
}  // namespace

void setup() {
  s_usb.begin(fs::config::SERIAL_BAUD);
  s_led.begin();
  if (!s_radio.begin()) {
    // The app still starts: it reports CONN_LOST and answers the station with error lines.
    const char* msg = "ERR not_delivered - esp-now failed to start; the float is unreachable\r\n";
    s_usb.write(msg, std::strlen(msg));
  }
  static fs::espb::BridgeHardware hw{s_radio, s_usb, s_led};
  static fs::espb::BridgeApp app(hw);
  s_app = &app;
  app.begin(static_cast<uint32_t>(millis()));
}

void loop() {
  s_app->tick(static_cast<uint32_t>(millis()));
}
