// ESPA, the float: board adapters wired into the portable FloatApp. Also built as espA_pool
// (-DPOOL_TEST_PROFILE selects the 70 cm pool mission in config.h).
//
// Boot order matters: Wire before any I2C device; the INA219 is set up at the slow init clock, the
// bus then runs at 400 kHz (the MS5837 limit) before the VL53L7CX firmware upload. A device that
// fails to start is reported on the console and left to the app, which sees its reads fail.
#include <Arduino.h>
#include <Wire.h>

#include <cstring>

#include "board/bar02_pressure.h"
#include "board/espnow_radio.h"
#include "board/fas_stepper.h"
#include "board/ina219_battery.h"
#include "board/leds.h"
#include "board/littlefs_store.h"
#include "board/nvs_settings.h"
#include "board/ota_portal.h"
#include "board/serial_console.h"
#include "board/vl53l7cx_range.h"
#include "config.h"
#include "float_app/float_app.h"

namespace {
constexpr uint32_t kI2cRunHz = 400000;

fs::board::SerialConsole s_console;
fs::board::EspNowRadio s_radio(fs::config::MAC_ESPB);
fs::board::FasStepper s_stepper;
fs::board::Bar02Pressure s_pressure;
fs::board::Vl53l7cxRange s_range;
fs::board::Ina219Battery s_battery;
fs::board::LittleFsStore s_files;
fs::board::NvsSettings s_settings;
fs::board::LedcRgbLed s_led;
fs::board::OtaPortal s_ota(s_radio, s_console);  // TRY_UPLOAD; refuses without build credentials
fs::espa::FloatApp* s_app = nullptr;

void report(const char* device, bool ok) {
  // Log-line form of the ESPA console ("# ..."), one line per device.
  s_console.write("# boot: ", 8);
  s_console.write(device, std::strlen(device));
  s_console.write(ok ? " ok\r\n" : " FAILED\r\n", ok ? 5 : 9);
}
}  // namespace

void setup() {
  s_console.begin(fs::config::SERIAL_BAUD);
  s_led.begin();
  report("nvs", s_settings.begin());
  report("littlefs", s_files.begin());
  report("esp-now", s_radio.begin());
  Wire.begin(fs::config::PIN_I2C_SDA, fs::config::PIN_I2C_SCL, fs::config::I2C_CLOCK_INIT_HZ);
  report("ina219", s_battery.begin());
  Wire.setClock(kI2cRunHz);
  report("bar02", s_pressure.begin());
  report("stepper", s_stepper.begin());
  report("vl53l7cx", s_range.begin());

  static fs::espa::FloatHardware hw{s_radio, s_stepper,  s_pressure, s_range,   s_battery,
                                    s_files, s_settings, s_led,      s_console, &s_ota};
  static fs::espa::FloatApp app(hw);
  s_app = &app;
  app.begin(static_cast<uint32_t>(millis()));
}

void loop() {
  s_app->tick(static_cast<uint32_t>(millis()));
}
