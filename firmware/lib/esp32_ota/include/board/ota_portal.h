// hal::OtaPortal: TRY_UPLOAD's access point with a firmware upload page, /log.csv and /status.json,
// on ESPAsyncWebServer and the core's Update class.
//
// Licence decision: no ElegantOTA (AGPL-3.0 would make the whole firmware AGPL). The upload handler
// here writes the image with Update (core, LGPL-2.1), firmware slot only: a filesystem image can never
// be uploaded, so the window cannot erase the mission log.
//
// Credentials come only from build flags FLOAT_AP_SSID / FLOAT_AP_PASSWORD (platformio.ini takes
// them from the environment or an untracked platformio_local.ini). Without them, or with a password
// WPA2 refuses (8..63 characters), open() refuses and says why on the console.
//
// Web callbacks run in the async_tcp task: they copy under a lock and never block; the reboot after a
// good upload is done by poll() from loop().
#pragma once

#include <ESPAsyncWebServer.h>
#include <freertos/FreeRTOS.h>

#include <atomic>
#include <cstdint>

#include "hal/console.h"
#include "hal/ota.h"

namespace fs::board {

class EspNowRadio;

class OtaPortal : public hal::OtaPortal {
 public:
  OtaPortal(EspNowRadio& radio, hal::Console& console);

  bool open(const char* log_path) override;
  void close() override;
  bool isOpen() const override { return open_; }
  void setStatusJson(const char* json) override;
  void poll() override;

 private:
  void registerRoutes();
  void say(const char* text);
  void handleUpload(const String& filename, size_t index, uint8_t* data, size_t len, bool final);

  EspNowRadio& radio_;
  hal::Console& console_;
  AsyncWebServer server_;
  bool routes_ = false;
  bool open_ = false;
  char log_path_[64] = {};

  portMUX_TYPE status_lock_ = portMUX_INITIALIZER_UNLOCKED;
  char status_json_[512] = "{}";  // guarded by status_lock_

  std::atomic<bool> upload_ok_{false};
  std::atomic<bool> reboot_requested_{false};
  uint32_t reboot_at_ms_ = 0;
};

}  // namespace fs::board
