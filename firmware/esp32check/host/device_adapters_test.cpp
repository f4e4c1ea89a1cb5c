// The traps the sensor, stepper and settings adapters must handle (esp32-api.md), checked on the
// host against a recording test double of the libraries (fake_devices.h).
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "board/bar02_pressure.h"
#include "board/fas_stepper.h"
#include "board/ina219_battery.h"
#include "board/nvs_settings.h"
#include "board/vl53l7cx_range.h"
#include "config.h"
#include "fake_devices.h"

namespace {

using fake::called;
using fake::callIndex;
namespace cfg = fs::config;

class DeviceTest : public ::testing::Test {
 protected:
  void SetUp() override { fake::resetDevices(); }
};

// ---- FastAccelStepper / DRV8825 --------------------------------------------------------------------

TEST_F(DeviceTest, StepperHoldsSleepAndResetHighAndUsesActiveLowEnable) {
  fs::board::FasStepper stepper;
  ASSERT_TRUE(stepper.begin());
  EXPECT_EQ(fake::devices().pin_level[cfg::PIN_MOTOR_SLEEP], HIGH);
  EXPECT_EQ(fake::devices().pin_level[cfg::PIN_MOTOR_RST], HIGH);
  EXPECT_EQ(fake::devices().pin_mode[cfg::PIN_MOTOR_SLEEP], OUTPUT);
  EXPECT_TRUE(called("fas.connect(" + std::to_string(cfg::PIN_MOTOR_STEP) + ")"));
  EXPECT_TRUE(called("fas.enablePin(" + std::to_string(cfg::PIN_MOTOR_EN) + ",1)")) << "EN is active low";
  EXPECT_TRUE(called("fas.dir(" + std::to_string(cfg::PIN_MOTOR_DIR) + ","));
  EXPECT_FALSE(fake::devices().outputs_enabled) << "no torque until the core moves";
}

TEST_F(DeviceTest, StepperWithoutAFreeStepGeneratorIsInertNotACrash) {
  fake::devices().stepper_slot_free = false;
  fs::board::FasStepper stepper;
  EXPECT_FALSE(stepper.begin());
  EXPECT_FALSE(stepper.ready());
  stepper.moveTo(100);
  stepper.setSpeedHz(500);
  stepper.forceStop();
  EXPECT_FALSE(stepper.isRunning());
  EXPECT_EQ(stepper.position(), 0);
  EXPECT_FALSE(called("fas.moveTo"));
}

TEST_F(DeviceTest, MoveToEnablesOutputsAndNeverBlocks) {
  fs::board::FasStepper stepper;
  ASSERT_TRUE(stepper.begin());
  stepper.moveTo(5000);
  EXPECT_TRUE(fake::devices().outputs_enabled);
  EXPECT_TRUE(called("fas.moveTo(5000,0)")) << "blocking=false";
  EXPECT_LT(callIndex("fas.enable"), callIndex("fas.moveTo(5000"));
}

TEST_F(DeviceTest, SpeedChangesReachARunningMove) {
  fs::board::FasStepper stepper;
  ASSERT_TRUE(stepper.begin());
  stepper.setSpeedHz(800);
  EXPECT_FALSE(called("fas.apply")) << "standstill: applied by the next move";
  stepper.moveTo(5000);
  stepper.setSpeedHz(300);
  EXPECT_TRUE(called("fas.apply")) << "FastAccelStepper applies new speeds only on request";
}

TEST_F(DeviceTest, PositionIsRewrittenOnlyAtStandstill) {
  fs::board::FasStepper stepper;
  ASSERT_TRUE(stepper.begin());
  stepper.moveTo(5000);
  stepper.setPosition(0);
  EXPECT_FALSE(called("fas.setPos"));
  stepper.forceStop();
  stepper.setPosition(0);
  EXPECT_TRUE(called("fas.setPos(0)"));
}

TEST_F(DeviceTest, DisablingOutputsStopsARunningMoveFirst) {
  fs::board::FasStepper stepper;
  ASSERT_TRUE(stepper.begin());
  stepper.moveTo(5000);
  fake::devices().calls.clear();
  stepper.disableOutputs();
  ASSERT_TRUE(called("fas.forceStop"));
  EXPECT_LT(callIndex("fas.forceStop"), callIndex("fas.disable"));
}

// ---- Bar02 ------------------------------------------------------------------------------------------

TEST_F(DeviceTest, Bar02SetsTheModelAfterInitAndFreshWaterDensity) {
  fs::board::Bar02Pressure bar02;
  EXPECT_TRUE(bar02.begin());
  ASSERT_TRUE(called("ms5837.model(1)")) << "02BA";
  EXPECT_LT(callIndex("ms5837.init"), callIndex("ms5837.model")) << "init() overwrites the model";
  EXPECT_TRUE(called("ms5837.density(997)"));
  EXPECT_EQ(fake::devices().tasks_created, 1) << "read() blocks ~40 ms: it runs in its own task";
}

TEST_F(DeviceTest, Bar02RetriesInitAndRejectsImplausibleSurfacePressure) {
  fake::devices().ms5837_init_failures = 2;
  fs::board::Bar02Pressure ok;
  EXPECT_TRUE(ok.begin());
  fake::resetDevices();
  fake::devices().ms5837_pressure = 15000.0f;  // 30BA formulas on a 02BA
  fs::board::Bar02Pressure wrong;
  EXPECT_FALSE(wrong.begin());
  EXPECT_FALSE(wrong.healthy());
  float p = 0, t = 0;
  EXPECT_FALSE(wrong.read(p, t)) << "no sample published";
}

// ---- VL53L7CX -----------------------------------------------------------------------------------------

TEST_F(DeviceTest, TofAbsentIsDetectedByTheProbeWithoutCallingInit) {
  fs::board::Vl53l7cxRange tof;
  EXPECT_FALSE(tof.begin());
  EXPECT_TRUE(called("wire.begin(" + std::to_string(cfg::I2C_ADDR_TOF) + ")"));
  EXPECT_FALSE(called("tof.init_sensor")) << "init_sensor() retries forever without an ACK";
  uint16_t mm = 0;
  EXPECT_FALSE(tof.readMm(mm));
  EXPECT_EQ(fake::devices().tasks_created, 0);
}

TEST_F(DeviceTest, TofPresentIsConfigured4x4BeforeTheFrequencyThenRanges) {
  fake::devices().i2c_present = {cfg::I2C_ADDR_TOF};
  fs::board::Vl53l7cxRange tof;
  ASSERT_TRUE(tof.begin());
  EXPECT_LT(callIndex("gpio.write(" + std::to_string(cfg::PIN_TOF_LPN) + ",1)"), callIndex("wire.begin"))
      << "LPn raised before the probe";
  EXPECT_LT(callIndex("wire.end"), callIndex("tof.init_sensor"));
  EXPECT_LT(callIndex("tof.resolution(16)"), callIndex("tof.frequency"));
  EXPECT_LT(callIndex("tof.frequency"), callIndex("tof.start"));
  EXPECT_EQ(fake::devices().tasks_created, 1);
}

TEST_F(DeviceTest, TofInitFailureIsReported) {
  fake::devices().i2c_present = {cfg::I2C_ADDR_TOF};
  fake::devices().tof_init_status = 66;
  fs::board::Vl53l7cxRange tof;
  EXPECT_FALSE(tof.begin());
  EXPECT_FALSE(called("tof.start"));
}

// ---- INA219 -------------------------------------------------------------------------------------------

TEST_F(DeviceTest, BatteryIsSupplySideMillivolts) {
  fs::board::Ina219Battery battery;
  uint16_t mv = 0;
  EXPECT_FALSE(battery.readMillivolts(mv)) << "before begin()";
  ASSERT_TRUE(battery.begin());
  EXPECT_TRUE(called("ina.ctor(" + std::to_string(cfg::I2C_ADDR_INA219) + ")"));
  ASSERT_TRUE(battery.readMillivolts(mv));
  EXPECT_EQ(mv, 12403) << "bus 12.400 V + 3 mV shunt drop";
  fake::devices().ina_ok = false;
  EXPECT_FALSE(battery.readMillivolts(mv)) << "an I2C error is not a voltage";
}

TEST_F(DeviceTest, BatteryCurrentIsTheShuntCurrent) {
  fs::board::Ina219Battery battery;
  float ma = -1.0f;
  EXPECT_FALSE(battery.readMilliamps(ma)) << "before begin()";
  ASSERT_TRUE(battery.begin());
  fake::devices().ina_current_ma = 412.5f;
  ASSERT_TRUE(battery.readMilliamps(ma));
  EXPECT_FLOAT_EQ(ma, 412.5f);
  EXPECT_TRUE(called("ina.current"));
  fake::devices().ina_current_ma = 5000.0f;
  EXPECT_FALSE(battery.readMilliamps(ma)) << "beyond the 3.2 A full scale of the 0.1 ohm shunt";
  fake::devices().ina_current_ma = 30.0f;
  fake::devices().ina_ok = false;
  EXPECT_FALSE(battery.readMilliamps(ma)) << "an I2C error is not a current";
}

// ---- NVS ------------------------------------------------------------------------------------------------

TEST_F(DeviceTest, SettingsRoundTripAndRefuseWhatNvsCannotStore) {
  fs::board::NvsSettings nvs;
  ASSERT_TRUE(nvs.begin());
  const float gains[3] = {0.17f, 0.0f, 0.13f};
  ASSERT_TRUE(nvs.put("pid", gains, sizeof gains));
  float back[3] = {};
  EXPECT_EQ(nvs.get("pid", back, sizeof back), sizeof gains);
  EXPECT_EQ(std::memcmp(back, gains, sizeof gains), 0);
  char small[4];
  EXPECT_EQ(nvs.get("pid", small, sizeof small), 0u) << "larger than the caller's buffer";
  EXPECT_EQ(nvs.get("missing", back, sizeof back), 0u);
  EXPECT_FALSE(called("nvs.error")) << "a missing key is checked with isKey() first";
  EXPECT_FALSE(nvs.put("a_key_longer_than_15", gains, sizeof gains));
  EXPECT_FALSE(nvs.put("", gains, sizeof gains));
}

}  // namespace
