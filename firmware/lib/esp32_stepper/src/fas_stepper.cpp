#include "board/fas_stepper.h"

#include <Arduino.h>
#include <FastAccelStepper.h>

#include "config.h"

namespace fs::board {

namespace {
// The engine runs a background task that generates the step ramps; it must outlive every stepper,
// so it lives here for the whole program.
FastAccelStepperEngine s_engine;
bool s_engine_started = false;

// Direction wiring as in the reference build (DIR low counts up) with 200 us settle time for the
// DRV8825 after a direction change. Logical sign conventions live in config.h (uToMotorPos).
constexpr bool kDirHighCountsUp = false;
constexpr uint16_t kDirChangeDelayUs = 200;
}  // namespace

bool FasStepper::begin() {
  // DRV8825 SLEEP and RST are active low: hold both HIGH so the driver runs.
  pinMode(config::PIN_MOTOR_SLEEP, OUTPUT);
  digitalWrite(config::PIN_MOTOR_SLEEP, HIGH);
  pinMode(config::PIN_MOTOR_RST, OUTPUT);
  digitalWrite(config::PIN_MOTOR_RST, HIGH);

  if (!s_engine_started) {
    s_engine.init();
    s_engine_started = true;
  }
  stepper_ = s_engine.stepperConnectToPin(config::PIN_MOTOR_STEP);
  if (stepper_ == nullptr) return false;
  stepper_->setDirectionPin(config::PIN_MOTOR_DIR, kDirHighCountsUp, kDirChangeDelayUs);
  stepper_->setEnablePin(config::PIN_MOTOR_EN, true);  // EN is active low on the DRV8825
  stepper_->setAutoEnable(false);                      // the core decides when torque is held
  stepper_->disableOutputs();
  stepper_->setSpeedInHz(config::MOTOR_MAX_SPEED_HZ);
  stepper_->setAcceleration(static_cast<int32_t>(config::MOTOR_ACCEL));
  return true;
}

void FasStepper::setSpeedHz(uint32_t steps_per_s) {
  if (stepper_ == nullptr || steps_per_s == 0) return;
  stepper_->setSpeedInHz(steps_per_s);
  // A new speed applies only on the next move command: push it into a running move now.
  if (stepper_->isRunning()) stepper_->applySpeedAcceleration();
}

void FasStepper::setAcceleration(uint32_t steps_per_s2) {
  if (stepper_ == nullptr || steps_per_s2 == 0) return;
  stepper_->setAcceleration(static_cast<int32_t>(steps_per_s2));
  if (stepper_->isRunning()) stepper_->applySpeedAcceleration();
}

void FasStepper::moveTo(int32_t position) {
  if (stepper_ == nullptr) return;
  // Auto-enable is off, so a move with the outputs off would lose every step.
  stepper_->enableOutputs();
  const MoveResultCode result = stepper_->moveTo(position);  // non-blocking; retargets a running move
  last_move_error_ = result == MOVE_OK ? 0 : static_cast<int>(result);
}

void FasStepper::forceStop() {
  if (stepper_ != nullptr) stepper_->forceStop();  // queue drains within ~20 ms; position stays valid
}

bool FasStepper::isRunning() const {
  return stepper_ != nullptr && stepper_->isRunning();
}

int32_t FasStepper::position() const {
  return stepper_ == nullptr ? 0 : stepper_->getCurrentPosition();
}

void FasStepper::setPosition(int32_t position) {
  // On the ESP32 the position may only be rewritten at standstill (homing / zeroing).
  if (stepper_ != nullptr && !stepper_->isRunning()) stepper_->setCurrentPosition(position);
}

void FasStepper::enableOutputs() {
  if (stepper_ != nullptr) stepper_->enableOutputs();
}

void FasStepper::disableOutputs() {
  if (stepper_ == nullptr) return;
  if (stepper_->isRunning()) stepper_->forceStop();  // never cut torque under a running ramp
  stepper_->disableOutputs();
}

}  // namespace fs::board
