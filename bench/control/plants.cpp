#include <algorithm>
#include <cmath>

#include "bench_plant.h"
#include "config.h"
#include "support/control_plant.h"

#ifdef CONTROL_BENCH_HAVE_SIM
#include "sim/actuator.h"
#include "sim/params.h"
#include "sim/plant.h"
#include "sim/sensors.h"
#endif

namespace fs::bench {

namespace {

class ControlPlantAdapter : public BenchPlant {
 public:
  explicit ControlPlantAdapter(const fs::test::PlantParams& p) : plant_(p, 0.0) {}
  void step(double dt) override { plant_.step(dt); }
  double physicsStepS() const override { return 0.002; }
  fs::hal::Stepper& stepper() override { return plant_.stepper(); }
  fs::hal::PressureSensor& pressure() override { return plant_.pressure(); }
  double surfaceZeroMbar() const override { return plant_.params().p_atm_mbar; }
  double time() const override { return plant_.time(); }
  double topDepth() const override { return plant_.topDepth(); }
  double bottomDepth() const override { return plant_.bottomDepth(); }
  double velocity() const override { return plant_.velocity(); }
  double trueU() const override { return plant_.trueU(); }
  double neutralU(double top) const override { return plant_.neutralU(top); }
  double pistonTravelMm() const override { return plant_.pistonTravelMm(); }
  uint32_t iceContacts() const override { return plant_.iceContacts(); }
  double minTopAfterDive() const override { return plant_.minTopAfterArm(); }

 private:
  fs::test::ControlPlant plant_;
};

std::unique_ptr<BenchPlant> makeControlPlant(const FloatDraw& d) {
  fs::test::PlantParams p;
  p.seed = d.seed;
  p.syringe_m3 = d.syringe_m3;
  p.air0_m3 = d.air0_m3;
  p.hull_dvdz_m3_per_m = d.hull_dvdz_m3_per_m;
  p.thermal_m3 = d.thermal_m3;
  p.thermal_tau_s = d.thermal_tau_s;
  p.water_temp_c = d.water_temp_c;
  p.cd = d.cd;
  p.ca = d.ca;
  p.b_lin = d.b_lin;
  p.noise_mbar = d.noise_mbar;
  p.latency_s = d.latency_s;
  p.zero_residual_mbar = d.zero_residual_mbar;
  p.stepper_speed_hz = d.stepper_speed_hz;
  p.stepper_accel = d.stepper_accel;
  p.missed_step_prob = d.missed_step_prob;
  fs::test::trimMassForNeutral(p, d.neutral_u, 1.5);
  return std::make_unique<ControlPlantAdapter>(p);
}

#ifdef CONTROL_BENCH_HAVE_SIM
class SimPlantAdapter : public BenchPlant {
 public:
  explicit SimPlantAdapter(const fs::sim::SimParams& p)
      : p_(p),
        plant_(p, fs::sim::Rng(p.seed, 11)),
        stepper_(p.actuator, fs::sim::Rng(p.seed, 12)),
        bar02_(p, fs::sim::Rng(p.seed, 13)),
        last_mm_(stepper_.truePositionMm()) {
    plant_.allowIce();  // GO is sent right away: the sheet is over the float from its first dive
  }
  void step(double dt) override {
    stepper_.advance(dt);
    plant_.step(dt, stepper_.trueU());
    const double mm = stepper_.truePositionMm();
    travel_mm_ += std::fabs(mm - last_mm_);
    last_mm_ = mm;
    const double temp = plant_.topDepthM() > -p_.pressure.port_below_top_m ? p_.water.temperature_c
                                                                           : plant_.hullTemperatureC();
    bar02_.advance(plant_.timeS(), plant_.topDepthM(), temp);
    if (plant_.topDepthM() >= 1.0) dived_ = true;
    if (dived_) min_top_ = std::min(min_top_, plant_.topDepthM());
  }
  double physicsStepS() const override { return p_.loop.physics_step_us * 1e-6; }
  fs::hal::Stepper& stepper() override { return stepper_; }
  fs::hal::PressureSensor& pressure() override { return bar02_; }
  double surfaceZeroMbar() const override { return p_.water.atmosphere_mbar; }
  double time() const override { return plant_.timeS(); }
  double topDepth() const override { return plant_.topDepthM(); }
  double bottomDepth() const override { return plant_.bottomDepthM(); }
  double velocity() const override { return plant_.velocityMS(); }
  double trueU() const override { return stepper_.trueU(); }
  double neutralU(double top) const override { return plant_.neutralU(top); }
  double pistonTravelMm() const override { return travel_mm_; }
  uint32_t iceContacts() const override {
    uint32_t n = 0;
    for (const auto& c : plant_.contacts()) n += c.surface == fs::sim::ContactSurface::Ice ? 1 : 0;
    return n;
  }
  double minTopAfterDive() const override { return min_top_; }

 private:
  fs::sim::SimParams p_;
  fs::sim::Plant plant_;
  fs::sim::SimStepper stepper_;
  fs::sim::SimBar02 bar02_;
  double last_mm_;
  double travel_mm_ = 0.0;
  bool dived_ = false;
  double min_top_ = 1e9;
};

std::unique_ptr<BenchPlant> makeSimPlant(const FloatDraw& d) {
  fs::sim::SimParams p;
  p.seed = d.seed;
  p.actuator.syringe_volume_m3 = d.syringe_m3;
  p.actuator.initial_position_mm = 0.0;          // homed before GO: believed 0 = true 0
  p.actuator.max_speed_hz = d.stepper_speed_hz;  // the configured speed is the motor's limit
  p.actuator.miss_probability = d.missed_step_prob;
  p.hull.air_volume_m3 = d.air0_m3;
  p.hull.compression_m3_per_m = d.hull_dvdz_m3_per_m;
  p.water.temperature_c = d.water_temp_c;
  p.water.reference_temperature_c = d.water_temp_c;  // drift only from the hull/water difference
  // Thermal drift: the hull starts off the water temperature by as much as makes its volume change by
  // thermal_m3 while it relaxes (cooling hull: negative thermal_m3, the float gets heavier).
  p.hull.initial_temperature_c =
      d.water_temp_c - d.thermal_m3 / (p.hull.thermal_alpha_per_k * p.hull.volume_full_m3);
  p.hull.thermal_tau_s = d.thermal_tau_s;
  p.hydro.drag_coefficient = d.cd;
  p.hydro.added_mass_coefficient = d.ca;
  p.hydro.linear_drag_n_s_per_m = d.b_lin;
  p.pressure.noise_mbar = d.noise_mbar;
  p.pressure.latency_s = d.latency_s;
  p.pressure.bias_mbar = d.zero_residual_mbar;
  // Trim the dry mass so the float is neutral at neutral_u with its top at 1.5 m, at GO.
  {
    const fs::sim::Plant probe(p, fs::sim::Rng(p.seed, 11));
    p.hull.mass_kg -= probe.netDownForceN(1.5, d.neutral_u) / config::GRAVITY;
  }
  return std::make_unique<SimPlantAdapter>(p);
}
#endif

}  // namespace

bool simPlantAvailable() {
#ifdef CONTROL_BENCH_HAVE_SIM
  return true;
#else
  return false;
#endif
}

std::unique_ptr<BenchPlant> makePlant(PlantModel model, const FloatDraw& draw) {
#ifdef CONTROL_BENCH_HAVE_SIM
  if (model == PlantModel::Sim) return makeSimPlant(draw);
#endif
  (void)model;
  return makeControlPlant(draw);
}

}  // namespace fs::bench
