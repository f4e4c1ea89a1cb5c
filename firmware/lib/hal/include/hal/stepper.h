// The syringe stepper (FastAccelStepper on the board). Positions are in the firmware's believed
// steps; the stepper moves in the background and every call returns at once.
#pragma once

#include <cstdint>

namespace fs::hal {

class Stepper {
 public:
  virtual ~Stepper() = default;
  virtual void setSpeedHz(uint32_t steps_per_s) = 0;
  virtual void setAcceleration(uint32_t steps_per_s2) = 0;
  virtual void moveTo(int32_t position) = 0;  // retargets a running move
  virtual void forceStop() = 0;               // abrupt stop, position stays valid
  virtual bool isRunning() const = 0;
  virtual int32_t position() const = 0;
  virtual void setPosition(int32_t position) = 0;  // only at standstill (homing)
  virtual void enableOutputs() = 0;
  virtual void disableOutputs() = 0;  // no holding torque; the geared screw does not back-drive
};

}  // namespace fs::hal
