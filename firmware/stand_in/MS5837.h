// Stand-in: bluerobotics/BlueRobotics_MS5837_Library at ef6f095 (MS5837.h). init() does not start
// Wire and (at HEAD) overwrites the model with the detected one; read() blocks about 40 ms.
#pragma once

#include "Arduino.h"
#include "Wire.h"

class MS5837 {
 public:
  static const float Pa;
  static const float bar;
  static const float mbar;
  static const uint8_t MS5837_30BA;
  static const uint8_t MS5837_02BA;
  static const uint8_t MS5837_UNRECOGNISED;

  MS5837();
  bool init(TwoWire& wirePort = Wire);
  bool begin(TwoWire& wirePort = Wire);
  void setModel(uint8_t model);
  uint8_t getModel();
  void setFluidDensity(float density);
  void read();
  float pressure(float conversion = 1.0f);
  float temperature();
  float depth();
  float altitude();
};
