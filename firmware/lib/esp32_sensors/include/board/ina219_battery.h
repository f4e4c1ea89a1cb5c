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
  // The shunt current (getCurrent_mA, 0.1 mA per bit with the 32 V / 2 A calibration, ±3.2 A full
  // scale on the 0.1 ohm shunt). false on a bus error, before begin() or beyond full scale.
  bool readMilliamps(float& ma) override;

 private:
  Adafruit_INA219 ina_;
  bool ready_ = false;
};

}  // namespace fs::board
