#include "board/ina219_battery.h"

#include <Wire.h>

#include "config.h"

namespace fs::board {

namespace {
constexpr float kMaxBusV = 32.0f;         // INA219 full scale in the 32 V range
constexpr float kMaxCurrentMa = 3200.0f;  // 320 mV shunt full scale / 0.1 ohm
}  // namespace

Ina219Battery::Ina219Battery() : ina_(config::I2C_ADDR_INA219) {}

bool Ina219Battery::begin() {
  ready_ = ina_.begin(&Wire);
  if (ready_) ina_.setCalibration_32V_2A();  // 0.1 ohm shunt, 32 V range: a 3S/4S pack fits
  return ready_;
}

bool Ina219Battery::readMillivolts(uint16_t& mv) {
  if (!ready_) return false;
  const float bus_v = ina_.getBusVoltage_V();
  if (!ina_.success()) return false;
  const float shunt_mv = ina_.getShuntVoltage_mV();
  if (!ina_.success()) return false;
  const float supply_mv = bus_v * 1000.0f + shunt_mv;
  if (supply_mv < 0.0f || supply_mv > kMaxBusV * 1000.0f) return false;
  mv = static_cast<uint16_t>(supply_mv + 0.5f);
  return true;
}

bool Ina219Battery::readMilliamps(float& ma) {
  if (!ready_) return false;
  // getCurrent_mA rewrites the calibration register first (a brown-out resets it to 0, which would
  // read as 0 mA), then reads the current register.
  const float current_ma = ina_.getCurrent_mA();
  if (!ina_.success()) return false;
  if (!(current_ma > -kMaxCurrentMa && current_ma < kMaxCurrentMa)) return false;
  ma = current_ma;
  return true;
}

}  // namespace fs::board
