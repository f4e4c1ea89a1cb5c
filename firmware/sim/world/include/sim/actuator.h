// The syringe drive as the firmware sees it (hal::Stepper: believed steps, trapezoidal motion in the
// background) and as it really is (true piston position, hard stops, missed steps), plus the TOF
// sensor that measures the true piston position.
#pragma once

#include <cstdint>

#include "hal/sensors.h"
#include "hal/stepper.h"
#include "sim/params.h"
#include "sim/rng.h"

namespace fs::sim {

class SimStepper : public hal::Stepper {
 public:
  SimStepper(const ActuatorParams& params, Rng rng);

  // hal::Stepper (the firmware's view)
  void setSpeedHz(uint32_t steps_per_s) override { speed_hz_ = steps_per_s; }
  void setAcceleration(uint32_t steps_per_s2) override { accel_ = steps_per_s2; }
  void moveTo(int32_t position) override;
  void forceStop() override;
  bool isRunning() const override { return running_; }
  int32_t position() const override { return believed_; }
  void setPosition(int32_t position) override;
  void enableOutputs() override { enabled_ = true; }
  void disableOutputs() override { enabled_ = false; }

  // Simulation side
  void advance(double dt_s);
  void loseSteps(int64_t n) { pending_losses_ += n; }  // the next n steps do not move the piston
  void powerCycle();  // ESPA reset: the driver forgets its count, the piston stays where it is
  double truePositionMm() const { return static_cast<double>(true_steps_) / p_.steps_per_mm; }
  double trueU() const;      // syringe fill fraction 0..1 from the true piston position
  double believedU() const;  // what the firmware's count means, by config::motorPosToU
  bool outputsEnabled() const { return enabled_; }
  int64_t missedSteps() const { return missed_; }
  int64_t blockedSteps() const { return blocked_; }  // pushed against a hard stop
  int64_t injectedLosses() const { return injected_; }
  double velocityHz() const { return v_; }

 private:
  void emitStep(int dir);

  ActuatorParams p_;
  Rng rng_;
  uint32_t speed_hz_ = config::MOTOR_MAX_SPEED_HZ;
  uint32_t accel_ = config::MOTOR_ACCEL;
  double pos_ = 0.0;      // believed, continuous
  int32_t believed_ = 0;  // believed, whole steps
  int32_t target_ = 0;
  double v_ = 0.0;  // steps/s, signed
  bool running_ = false;
  bool enabled_ = true;
  int64_t true_steps_;
  int64_t back_stop_;
  int64_t front_stop_;
  int64_t pending_losses_ = 0;
  int64_t missed_ = 0;
  int64_t blocked_ = 0;
  int64_t injected_ = 0;
};

// VL53L7CX: distance to the piston (raw offset removed), new frame at tof_rate_hz, with noise and
// dropouts.
class SimTof : public hal::RangeSensor {
 public:
  SimTof(const ActuatorParams& params, const SimStepper& stepper, Rng rng);
  bool readMm(uint16_t& distance_mm) override;
  void advance(double now_s);
  double trueDistanceMm() const;
  // A fault: every read fails (lost I2C, ranging error) while set.
  void setFailing(bool failing) { failing_ = failing; }
  uint64_t failedReads() const { return failed_reads_; }

 private:
  ActuatorParams p_;
  const SimStepper& stepper_;
  Rng rng_;
  double next_frame_s_ = 0.0;
  bool valid_ = false;
  uint16_t last_mm_ = 0;
  bool failing_ = false;
  uint64_t failed_reads_ = 0;
};

}  // namespace fs::sim
