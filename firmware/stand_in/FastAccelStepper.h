// Stand-in: gin66/FastAccelStepper 1.2.x public API (FastAccelStepper.h), the calls the stepper
// adapter makes. moveTo/move return the MoveResultCode enum class since 0.33.
#pragma once

#include <stdint.h>

// Result codes (fas_arch/result_codes.h): enum classes with macro aliases; `r == 0` does not compile.
enum class MoveResultCode : int8_t {
  OK = 0,
  ErrorNoDirectionPin = -1,
  ErrorSpeedIsUndefined = -2,
  ErrorAccelerationIsUndefined = -3
};
bool moveIsOk(MoveResultCode status);
const char* toString(MoveResultCode code);
#define MOVE_OK MoveResultCode::OK
#define MOVE_ERR_NO_DIRECTION_PIN MoveResultCode::ErrorNoDirectionPin
#define MOVE_ERR_SPEED_IS_UNDEFINED MoveResultCode::ErrorSpeedIsUndefined
#define MOVE_ERR_ACCELERATION_IS_UNDEFINED MoveResultCode::ErrorAccelerationIsUndefined

enum class DelayResultCode : int8_t { OK = 0, TOO_LOW = -1, TOO_HIGH = -2 };
#define DELAY_OK DelayResultCode::OK

// ESP32 step generators (FastAccelStepperEngine.h): macro aliases of an enum class.
enum class FasDriver : uint8_t { MCPWM_PCNT = 0, RMT = 1, DONT_CARE = 255 };
#define DRIVER_MCPWM_PCNT FasDriver::MCPWM_PCNT
#define DRIVER_RMT FasDriver::RMT
#define DRIVER_DONT_CARE FasDriver::DONT_CARE

#define PIN_UNDEFINED 0xff

class FastAccelStepper {
 public:
  void setDirectionPin(uint8_t dirPin, bool dirHighCountsUp = true, uint16_t dir_change_delay_us = 0);
  void setEnablePin(uint8_t enablePin, bool low_active_enables_stepper = true);
  void setAutoEnable(bool auto_enable);
  DelayResultCode setDelayToEnable(uint32_t delay_us);
  void setDelayToDisable(uint16_t delay_ms);
  bool enableOutputs();
  bool disableOutputs();

  int8_t setSpeedInHz(uint32_t speed_hz);
  int8_t setSpeedInUs(uint32_t min_step_us);
  int8_t setAcceleration(int32_t step_s_s);
  void applySpeedAcceleration();

  MoveResultCode move(int32_t move, bool blocking = false);
  MoveResultCode moveTo(int32_t position, bool blocking = false);
  void stopMove();
  void forceStop();
  void forceStopAndNewPosition(int32_t new_pos);

  bool isRunning();
  bool isStopping();
  int32_t getCurrentPosition();
  void setCurrentPosition(int32_t new_pos);
  int32_t targetPos();
  uint8_t rampState();
};

class FastAccelStepperEngine {
 public:
  void init(uint8_t cpu_core = 255);
  FastAccelStepper* stepperConnectToPin(uint8_t step_pin, FasDriver driver = DRIVER_DONT_CARE);
  void task_rate(uint8_t delay_ms);
};
