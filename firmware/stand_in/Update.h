// Stand-in: arduino-esp32 Update (libraries/Update): writes an uploaded image to the idle OTA slot.
#pragma once

#include "Arduino.h"

#define UPDATE_SIZE_UNKNOWN 0xFFFFFFFF
#define U_FLASH 0
#define U_SPIFFS 100

class UpdateClass {
 public:
  UpdateClass();
  bool begin(size_t size = UPDATE_SIZE_UNKNOWN, int command = U_FLASH, int ledPin = -1, uint8_t ledOn = LOW,
             const char* label = nullptr);
  size_t write(uint8_t* data, size_t len);
  bool end(bool evenIfRemaining = false);
  void abort();
  bool hasError();
  const char* errorString();
  bool isRunning();
  bool isFinished();
  size_t progress();
};
extern UpdateClass Update;
