// Hardware-in-the-loop (HIL) on ESPA: float-sim's own plant (lib/pool_model, the model float-sim and
// the benchmarks fly) runs on the board, driven by the piston position the real stepper reports, and
// its hydrostatic pressure replaces the Bar02 reading. TOF, battery, motor, radio and the flash log
// stay real, so a dry float on the bench flies a whole mission with its syringes moving.
//
// Safe by construction: off at every boot (RAM only); switched on only while idle with the real
// Bar02 at surface pressure (FloatApp checks); every frame carries kFlagSimulated, every log row the
// hil column, STATUS and the LED say so. Fixed memory: the plant and its parameters are members,
// re-initialised in place; nothing is allocated after construction.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/radio.h"
#include "hal/sensors.h"
#include "sim/params.h"
#include "sim/plant.h"

namespace fs::espa {

// The SIM_CONFIG parameters, in our model's terms (named form `SIM_CONFIG key=value ...`).
struct HilConfig {
  float neutral_u = 0.5f;              // u of neutral buoyancy with the top at kNeutralRefDepthM
  float pool_depth_m = 4.0f;           // floor
  float drag_coefficient = 0.9f;       // C_d, axial, frontal area
  float syringe_ml = 38.9f;            // full-stroke volume: the authority of u
  float air_ml = 2.0f;                 // trapped air at the surface (Boyle)
  float ice = 1.0f;                    // 1: the ice sheet at the surface once the float has dived
  float radio_off_under_water = 0.0f;  // 1: frames are lost while the simulated antenna is submerged
};

struct HilKey {
  const char* name;
  float HilConfig::* field;
  float min, max;
  const char* what;
};
// The named keys with their ranges, for SIM_CONFIG's parser, its errors and SIM_GET.
const HilKey* hilKeys(size_t& count);

class HilPool {
 public:
  static constexpr double kNeutralRefDepthM = 1.5;  // where neutral_u holds (docs/physics.md §3's trim)
  static constexpr uint32_t kStepMs = 1;            // the plant's semi-implicit Euler step
  // A loop stalled longer than this lags the pool (SIM_GET shows the lag) instead of bursting:
  // bench-hil prices a tick of this many steps.
  static constexpr uint32_t kMaxStepsPerTick = 10;

  HilPool();
  HilPool(const HilPool&) = delete;
  HilPool& operator=(const HilPool&) = delete;

  bool active() const { return active_; }
  // Starts the simulated pool at the surface, held there until release() (a mission or bench move
  // starts), with the surface pressure the real Bar02 reads now.
  void start(uint32_t now_ms, float surface_mbar);
  void stop() { active_ = false; }
  void release() { plant_.setHeld(false); }
  void clearIce() { plant_.clearIce(); }
  const HilConfig& config() const { return cfg_; }
  void configure(const HilConfig& cfg);  // takes effect at once (re-initialises the pool)
  // Parses SIM_CONFIG's arguments (the text after the command word) on top of the current config:
  // either the reference firmware's four positionals `<uNeutral> <accelGain> <dragQuad> <poolDepth>`,
  // mapped onto our model (docs/hil.md), or any number of `key=value`. On error returns false and
  // says why in `err` (naming the valid keys and ranges); `cfg` is then untouched.
  bool parseConfig(const char* args, HilConfig& cfg, char* err, size_t cap) const;

  // Advances the plant to now_ms in 1-ms steps with u from the stepper's reported position.
  void advance(uint32_t now_ms, int32_t stepper_position);

  double topDepthM() const { return plant_.topDepthM(); }
  double velocityMS() const { return plant_.velocityMS(); }
  double pressureMbar() const;  // at the Bar02 port, exact
  // One Bar02 conversion of it: float-sim's sensor noise (pressure.noise_mbar) and quantisation, so
  // the core's stuck-sensor watch sees a live sensor while the float rests on the floor.
  double samplePressureMbar();
  double antennaClearanceM() const;
  bool radioBlocked() const;
  uint32_t lagMs() const { return lag_ms_; }
  uint32_t steps() const { return steps_; }
  // The model's equivalents in the reference firmware's terms (SIM_GET).
  double accelGain() const;  // m/s^2 per unit u
  double dragQuad() const;   // 1/m
  static double uFromPosition(int32_t stepper_position);
  const sim::Plant& plant() const { return plant_; }

 private:
  void rebuild();
  static sim::SimParams paramsFor(const HilConfig& cfg);

  HilConfig cfg_;
  sim::SimParams params_;
  sim::Plant plant_;
  bool active_ = false;
  float surface_mbar_ = 1013.25f;
  uint32_t last_ms_ = 0;
  uint32_t lag_ms_ = 0;
  uint32_t steps_ = 0;
  int32_t position_ = 0;
  sim::Rng noise_{1, sim::streamId("hil-bar02")};
};

// The Bar02 as the core sees it: the real sensor, or the pool's pressure while HIL is on (with the
// real sensor's temperature when it answers). The real sensor keeps being read either way.
class HilPressure : public hal::PressureSensor {
 public:
  HilPressure(hal::PressureSensor& real, HilPool& pool) : real_(real), pool_(pool) {}
  bool read(float& pressure_mbar, float& temperature_c) override;
  // The real Bar02's latest read (HIL's "at the surface" check uses it, never the simulated one).
  bool realValid() const { return real_ok_; }
  float realMbar() const { return real_mbar_; }

 private:
  hal::PressureSensor& real_;
  HilPool& pool_;
  bool real_ok_ = false;
  float real_mbar_ = 0;
};

// The radio as the core sees it: the real one, except that with radio_off_under_water set and the
// simulated antenna under water, frames go nowhere (no MAC ack: Failed) and nothing is heard.
class HilRadio : public hal::Radio {
 public:
  HilRadio(hal::Radio& real, const HilPool& pool) : real_(real), pool_(pool) {}
  bool send(const uint8_t* data, size_t len) override;
  hal::SendResult sendResult() const override;
  size_t receive(uint8_t* buf, size_t cap) override;
  int8_t lastRssi() const override { return real_.lastRssi(); }

 private:
  hal::Radio& real_;
  const HilPool& pool_;
  bool swallowed_ = false;  // the last send went into the (simulated) water
};

}  // namespace fs::espa
