// Host test double of the device libraries the sensor, stepper and NVS adapters call (declared in
// firmware/stand_in): records the calls in order and returns scripted values.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace fake {

struct DeviceState {
  std::vector<std::string> calls;  // "lib.call(args)" in call order
  std::map<uint8_t, int> pin_level;
  std::map<uint8_t, uint8_t> pin_mode;
  int tasks_created = 0;
  // I2C: addresses that ACK a probe.
  std::vector<uint8_t> i2c_present;
  // FastAccelStepper
  bool stepper_slot_free = true;
  bool stepper_running = false;
  bool outputs_enabled = false;
  int32_t stepper_position = 0;
  // MS5837
  int ms5837_init_failures = 0;  // init() fails this many times first
  float ms5837_pressure = 1013.0f;
  // VL53L7CX
  int tof_init_status = 0;
  // INA219
  bool ina_present = true;
  float ina_bus_v = 12.4f;
  float ina_shunt_mv = 3.0f;
  float ina_current_ma = 30.0f;
  bool ina_ok = true;
  // Preferences
  std::map<std::string, std::vector<uint8_t>> nvs;
};

DeviceState& devices();
void resetDevices();
bool called(const std::string& call);
// Index of the first call starting with `prefix`, -1 if none.
int callIndex(const std::string& prefix);

}  // namespace fake
