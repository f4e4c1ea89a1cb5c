// hal::Stepper on FastAccelStepper driving the DRV8825 (pins from config.h).
#pragma once

#include <cstdint>

#include "hal/stepper.h"

class FastAccelStepper;

namespace fs::board {

class FasStepper : public hal::Stepper {
 public:
  // Holds SLEEP and RST HIGH, starts the engine and connects STEP/DIR/EN. false: no free step
  // generator for the pin (stepperConnectToPin returned NULL); every call is then a no-op and
  // isRunning() stays false.
  bool begin();
  bool ready() const { return stepper_ != nullptr; }

  void setSpeedHz(uint32_t steps_per_s) override;
  void setAcceleration(uint32_t steps_per_s2) override;
  void moveTo(int32_t position) override;
  void forceStop() override;
  bool isRunning() const override;
  int32_t position() const override;
  void setPosition(int32_t position) override;
  void enableOutputs() override;
  void disableOutputs() override;

  // The last rejected moveTo (MoveResultCode as int, 0 = none), for bench diagnostics.
  int lastMoveError() const { return last_move_error_; }

 private:
  FastAccelStepper* stepper_ = nullptr;
  int last_move_error_ = 0;
};

}  // namespace fs::board
