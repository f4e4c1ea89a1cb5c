// hal::Battery on the Adafruit INA219 driver (BSD; chosen over Zanduino INA, GPL-3.0, whose device
// table would sit at EEPROM offset 0).
#pragma once

#include <Adafruit_INA219.h>

#include <cstdint>

#include "hal/sensors.h"

namespace fs::board {

class Ina219Battery : public hal::Battery {
 public:
  Ina219Battery();
  // Call after Wire.begin(). false: no INA219 at 0x40.
  bool begin();
  // Battery (supply-side) voltage: the INA219's bus voltage is measured at V- (load side), so the
  // shunt drop is added back. Two short I2C reads; false on a bus error or before begin().
  bool readMillivolts(uint16_t& mv) override;

 private:
  Adafruit_INA219 ina_;
  bool ready_ = false;
};

}  // namespace fs::board
