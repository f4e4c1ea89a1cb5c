#include "fake_devices.h"

#include <Adafruit_INA219.h>
#include <Arduino.h>
#include <FastAccelStepper.h>
#include <MS5837.h>
#include <Preferences.h>
#include <Wire.h>
#include <vl53l7cx_class.h>

#include <algorithm>
#include <cstring>

namespace fake {
namespace {
DeviceState g_dev;
FastAccelStepper g_stepper;
uint8_t g_probe_address = 0;

void log(const std::string& call) {
  g_dev.calls.push_back(call);
}
}  // namespace

DeviceState& devices() {
  return g_dev;
}
void resetDevices() {
  g_dev = DeviceState{};
}
bool called(const std::string& call) {
  return callIndex(call) >= 0;
}
int callIndex(const std::string& prefix) {
  for (size_t i = 0; i < g_dev.calls.size(); ++i) {
    if (g_dev.calls[i].rfind(prefix, 0) == 0) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace fake

using fake::g_dev;
using fake::log;

// ---- core GPIO, timing, tasks ----------------------------------------------------------------------
void pinMode(uint8_t pin, uint8_t mode) {
  g_dev.pin_mode[pin] = mode;
}
void digitalWrite(uint8_t pin, uint8_t val) {
  g_dev.pin_level[pin] = val;
  log("gpio.write(" + std::to_string(pin) + "," + std::to_string(val) + ")");
}
void delay(uint32_t ms) {
  log("delay(" + std::to_string(ms) + ")");
}
extern "C" BaseType_t xTaskCreatePinnedToCore(TaskFunction_t, const char* name, uint32_t, void*, UBaseType_t,
                                              TaskHandle_t* handle, BaseType_t) {
  ++g_dev.tasks_created;
  log(std::string("task.create(") + name + ")");
  if (handle != nullptr) *handle = &g_dev;
  return pdPASS;
}
extern "C" void vTaskDelay(TickType_t) {}

// ---- Wire ------------------------------------------------------------------------------------------
TwoWire Wire(0);
TwoWire::TwoWire(uint8_t) {}
Print::~Print() {}
size_t Print::write(const uint8_t*, size_t) {
  return 0;
}
int Print::availableForWrite() {
  return 0;
}
void Print::flush() {}
size_t TwoWire::write(uint8_t) {
  return 1;
}
size_t TwoWire::write(const uint8_t*, size_t n) {
  return n;
}
int TwoWire::available() {
  return 0;
}
int TwoWire::read() {
  return -1;
}
int TwoWire::peek() {
  return -1;
}
void TwoWire::flush() {}
void TwoWire::beginTransmission(uint8_t address) {
  fake::g_probe_address = address;
  log("wire.begin(" + std::to_string(address) + ")");
}
uint8_t TwoWire::endTransmission() {
  const auto& p = g_dev.i2c_present;
  const bool ack = std::find(p.begin(), p.end(), fake::g_probe_address) != p.end();
  log("wire.end()");
  return ack ? 0 : 2;  // 2 = NACK on address
}

// ---- FastAccelStepper -----------------------------------------------------------------------------
void FastAccelStepperEngine::init(uint8_t) {
  log("fas.init");
}
FastAccelStepper* FastAccelStepperEngine::stepperConnectToPin(uint8_t pin, FasDriver) {
  log("fas.connect(" + std::to_string(pin) + ")");
  return g_dev.stepper_slot_free ? &fake::g_stepper : nullptr;
}
void FastAccelStepper::setDirectionPin(uint8_t pin, bool high_counts_up, uint16_t delay_us) {
  log("fas.dir(" + std::to_string(pin) + "," + std::to_string(high_counts_up) + "," +
      std::to_string(delay_us) + ")");
}
void FastAccelStepper::setEnablePin(uint8_t pin, bool low_active) {
  log("fas.enablePin(" + std::to_string(pin) + "," + std::to_string(low_active) + ")");
}
void FastAccelStepper::setAutoEnable(bool on) {
  log("fas.autoEnable(" + std::to_string(on) + ")");
}
bool FastAccelStepper::enableOutputs() {
  g_dev.outputs_enabled = true;
  log("fas.enable");
  return true;
}
bool FastAccelStepper::disableOutputs() {
  g_dev.outputs_enabled = false;
  log("fas.disable");
  return true;
}
int8_t FastAccelStepper::setSpeedInHz(uint32_t hz) {
  log("fas.speed(" + std::to_string(hz) + ")");
  return 0;
}
int8_t FastAccelStepper::setAcceleration(int32_t a) {
  log("fas.accel(" + std::to_string(a) + ")");
  return a > 0 ? 0 : -1;
}
void FastAccelStepper::applySpeedAcceleration() {
  log("fas.apply");
}
MoveResultCode FastAccelStepper::moveTo(int32_t pos, bool blocking) {
  log("fas.moveTo(" + std::to_string(pos) + "," + std::to_string(blocking) + ")");
  g_dev.stepper_running = pos != g_dev.stepper_position;
  return MOVE_OK;
}
void FastAccelStepper::forceStop() {
  g_dev.stepper_running = false;
  log("fas.forceStop");
}
bool FastAccelStepper::isRunning() {
  return g_dev.stepper_running;
}
int32_t FastAccelStepper::getCurrentPosition() {
  return g_dev.stepper_position;
}
void FastAccelStepper::setCurrentPosition(int32_t p) {
  g_dev.stepper_position = p;
  log("fas.setPos(" + std::to_string(p) + ")");
}

// ---- MS5837 ---------------------------------------------------------------------------------------
const uint8_t MS5837::MS5837_30BA = 0;
const uint8_t MS5837::MS5837_02BA = 1;
const uint8_t MS5837::MS5837_UNRECOGNISED = 255;
MS5837::MS5837() {}
bool MS5837::init(TwoWire&) {
  log("ms5837.init");
  if (g_dev.ms5837_init_failures > 0) {
    --g_dev.ms5837_init_failures;
    return false;
  }
  return true;
}
void MS5837::setModel(uint8_t model) {
  log("ms5837.model(" + std::to_string(model) + ")");
}
void MS5837::setFluidDensity(float d) {
  log("ms5837.density(" + std::to_string(static_cast<int>(d)) + ")");
}
void MS5837::read() {
  log("ms5837.read");
}
float MS5837::pressure(float conversion) {
  return g_dev.ms5837_pressure * conversion;
}
float MS5837::temperature() {
  return 20.0f;
}

// ---- VL53L7CX -------------------------------------------------------------------------------------
VL53L7CX::VL53L7CX(TwoWire*, int lpn_pin, int) {
  log("tof.ctor(" + std::to_string(lpn_pin) + ")");
}
VL53L7CX::~VL53L7CX() {}
int VL53L7CX::begin() {
  log("tof.begin");
  return 0;
}
int VL53L7CX::end() {
  return 0;
}
int VL53L7CX::init_sensor(uint8_t) {
  log("tof.init_sensor");
  return g_dev.tof_init_status;
}
uint8_t VL53L7CX::vl53l7cx_set_resolution(uint8_t r) {
  log("tof.resolution(" + std::to_string(r) + ")");
  return 0;
}
uint8_t VL53L7CX::vl53l7cx_set_ranging_frequency_hz(uint8_t hz) {
  log("tof.frequency(" + std::to_string(hz) + ")");
  return hz >= 1 && hz <= 60 ? 0 : VL53L7CX_STATUS_INVALID_PARAM;
}
uint8_t VL53L7CX::vl53l7cx_start_ranging() {
  log("tof.start");
  return 0;
}
uint8_t VL53L7CX::vl53l7cx_check_data_ready(uint8_t* ready) {
  *ready = 0;
  return 0;
}
uint8_t VL53L7CX::vl53l7cx_get_ranging_data(VL53L7CX_ResultsData*) {
  return 0;
}

// ---- Adafruit INA219 ------------------------------------------------------------------------------
Adafruit_INA219::Adafruit_INA219(uint8_t addr) {
  log("ina.ctor(" + std::to_string(addr) + ")");
}
Adafruit_INA219::~Adafruit_INA219() {}
bool Adafruit_INA219::begin(TwoWire*) {
  log("ina.begin");
  return g_dev.ina_present;
}
void Adafruit_INA219::setCalibration_32V_2A() {
  log("ina.cal32V2A");
}
float Adafruit_INA219::getBusVoltage_V() {
  return g_dev.ina_bus_v;
}
float Adafruit_INA219::getShuntVoltage_mV() {
  return g_dev.ina_shunt_mv;
}
float Adafruit_INA219::getCurrent_mA() {
  log("ina.current");
  return g_dev.ina_current_ma;
}
bool Adafruit_INA219::success() {
  return g_dev.ina_ok;
}

// ---- Preferences ----------------------------------------------------------------------------------
Preferences::Preferences() {}
Preferences::~Preferences() {}
bool Preferences::begin(const char* name, bool read_only, const char*) {
  log(std::string("nvs.begin(") + name + "," + std::to_string(read_only) + ")");
  return true;
}
bool Preferences::isKey(const char* key) {
  return g_dev.nvs.count(key) != 0;
}
size_t Preferences::getBytesLength(const char* key) {
  auto it = g_dev.nvs.find(key);
  if (it == g_dev.nvs.end()) log("nvs.error(missing key read)");
  return it == g_dev.nvs.end() ? 0 : it->second.size();
}
size_t Preferences::getBytes(const char* key, void* buf, size_t max_len) {
  auto it = g_dev.nvs.find(key);
  if (it == g_dev.nvs.end() || it->second.size() > max_len) return 0;
  std::memcpy(buf, it->second.data(), it->second.size());
  return it->second.size();
}
size_t Preferences::putBytes(const char* key, const void* value, size_t len) {
  const auto* b = static_cast<const uint8_t*>(value);
  g_dev.nvs[key] = std::vector<uint8_t>(b, b + len);
  return len;
}
