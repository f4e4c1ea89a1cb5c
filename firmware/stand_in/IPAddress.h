// Stand-in: arduino-esp32 IPAddress (only what the adapters print).
#pragma once

#include "Arduino.h"

class IPAddress {
 public:
  IPAddress();
  String toString() const;
};
