// Bar02 pressure sensor and INA219 battery monitor models (docs/physics.md §2.8).
#pragma once

#include <cstdint>
#include <deque>

#include "hal/sensors.h"
#include "sim/params.h"
#include "sim/power.h"
#include "sim/rng.h"

namespace fs::sim {

// MS5837-02BA: conversions at rate_hz; a value sampled at t becomes readable at t + latency_s, with
// white noise, a fixed bias and 0.01 mbar quantisation. Can be stuck (the last value repeats) or
// failing (every read fails, as on an I2C error or a bad PROM CRC) by a fault.
class SimBar02 : public hal::PressureSensor {
 public:
  SimBar02(const SimParams& params, Rng rng);
  bool read(float& pressure_mbar, float& temperature_c) override;

  // Called every physics step with the true top depth and the water temperature.
  void advance(double now_s, double top_depth_m, double temperature_c);
  double truePressureMbar(double top_depth_m) const;
  void setStuck(bool stuck);
  bool stuck() const { return stuck_; }
  void setFailing(bool failing) { failing_ = failing; }
  uint64_t failedReads() const { return failed_reads_; }
  // The firmware's view: what the last read() returned, and how many reads saw a frozen value.
  float lastReadMbar() const { return last_read_mbar_; }
  uint64_t reads() const { return reads_; }
  uint64_t stuckReads() const { return stuck_reads_; }

 private:
  struct Sample {
    double ready_s;
    float mbar;
    float temp_c;
  };
  PressureParams p_;
  double rho_;
  double atm_mbar_;
  Rng rng_;
  double next_conversion_s_ = 0.0;
  std::deque<Sample> pending_;
  bool valid_ = false;
  float mbar_ = 0.0f;
  float temp_c_ = 0.0f;
  bool stuck_ = false;
  bool failing_ = false;
  uint64_t failed_reads_ = 0;
  float last_read_mbar_ = 0.0f;
  uint64_t reads_ = 0;
  uint64_t stuck_reads_ = 0;
};

// INA219 on the battery: the current the float draws (sim/power.h) and the battery voltage, with a
// slow drain, the sag of that current through the internal resistance, and an extra sag injected by a
// fault.
class SimBattery : public hal::Battery {
 public:
  SimBattery(const BatteryParams& battery, const PowerModel& model, double noise_ma, Rng rng)
      : p_(battery), model_(model), noise_ma_(noise_ma), rng_(rng) {}
  bool readMillivolts(uint16_t& mv) override;
  bool readMilliamps(float& ma) override;
  void update(double now_s, const PowerState& load);
  void setExtraSagV(double v) { extra_sag_v_ = v; }
  double trueVolts() const { return volts_; }
  double trueAmps() const { return amps_; }
  double openVolts() const;
  uint16_t lastReadMv() const { return last_mv_; }
  const PowerModel& model() const { return model_; }

 private:
  BatteryParams p_;
  PowerModel model_;
  double noise_ma_;
  Rng rng_;
  double now_s_ = 0.0;
  double extra_sag_v_ = 0.0;
  double volts_ = 0.0;
  double amps_ = 0.0;
  uint16_t last_mv_ = 0;
};

}  // namespace fs::sim
