// Stand-in: adafruit/Adafruit_INA219 1.2.x (Adafruit_INA219.h). Bus voltage is measured at V-
// (load side).
#pragma once

#include "Arduino.h"
#include "Wire.h"

#define INA219_ADDRESS (0x40)

class Adafruit_INA219 {
 public:
  Adafruit_INA219(uint8_t addr = INA219_ADDRESS);
  ~Adafruit_INA219();
  bool begin(TwoWire* theWire = &Wire);
  void setCalibration_32V_2A();
  void setCalibration_32V_1A();
  void setCalibration_16V_400mA();
  float getBusVoltage_V();
  float getShuntVoltage_mV();
  float getCurrent_mA();
  float getPower_mW();
  void powerSave(bool on);
  bool success();
};
