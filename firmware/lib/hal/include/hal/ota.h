// TRY_UPLOAD's service window: an access point with firmware upload, the mission CSV (/log.csv)
// and a JSON status (/status.json). The adapter suspends ESP-NOW while open and restores it on
// close. Credentials come from build configuration, never from the repository.
#pragma once

#include <cstdint>

namespace fs::hal {

class OtaPortal {
 public:
  virtual ~OtaPortal() = default;
  virtual bool open(const char* log_path) = 0;  // false: AP could not start (ESP-NOW left running)
  virtual void close() = 0;                     // restores ESP-NOW
  virtual bool isOpen() const = 0;
  virtual void setStatusJson(const char* json) = 0;  // served at /status.json
  virtual void poll() = 0;                           // call from tick while open
};

}  // namespace fs::hal
