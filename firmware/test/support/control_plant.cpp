#include "support/control_plant.h"

#include <algorithm>

#include "config.h"
#include "sim/rng.h"

namespace fs::test {

fs::sim::SimParams simParamsFor(const PlantParams& p) {
  fs::sim::SimParams s;
  s.seed = p.seed;
  s.actuator.syringe_volume_m3 = p.syringe_m3;
  s.actuator.initial_position_mm = 0.0;  // homed: believed 0 = true 0
  s.hull.compression_m3_per_m = p.hull_dvdz_m3_per_m;
  s.hull.air_volume_m3 = p.air0_m3;
  // Thermal drift: the hull starts off the water temperature by as much as makes its volume change
  // by thermal_m3 while it relaxes.
  s.hull.initial_temperature_c =
      s.water.temperature_c - p.thermal_m3 / (s.hull.thermal_alpha_per_k * s.hull.volume_full_m3);
  s.hull.thermal_tau_s = p.thermal_tau_s;
  s.hydro.drag_coefficient = p.cd;
  s.pressure.noise_mbar = p.noise_mbar;
  s.pool.ice_arm_top_depth_m = 0.10;  // the sheet is over the float once its top has been this deep
  {
    const fs::sim::Plant probe(s, fs::sim::Rng(s.seed, 1));
    s.hull.mass_kg -= probe.netDownForceN(1.5, p.neutral_u) / config::GRAVITY;
  }
  if (p.kb_scale != 1.0) {  // less inertia, same buoyancy: dry mass kept, added mass absorbs it
    const double rho = s.waterDensity();
    const double total =
        (s.hull.mass_kg + s.hydro.added_mass_coefficient * rho * s.hull.volume_full_m3) / p.kb_scale;
    s.hydro.added_mass_coefficient = (total - s.hull.mass_kg) / (rho * s.hull.volume_full_m3);
  }
  return s;
}

ControlPlant::ControlPlant(const PlantParams& params, double start_top_m)
    : sim_([&] {
        fs::sim::SimParams s = simParamsFor(params);
        s.pool.initial_top_depth_m = start_top_m;
        return s;
      }()),
      plant_(sim_, fs::sim::Rng(sim_.seed, fs::sim::streamId("plant"))),
      stepper_(sim_.actuator, fs::sim::Rng(sim_.seed, fs::sim::streamId("stepper"))),
      bar02_(sim_, fs::sim::Rng(sim_.seed, fs::sim::streamId("bar02"))) {
  stepper_.setSpeedHz(static_cast<uint32_t>(params.stepper_speed_hz));
  plant_.allowIce();
}

void ControlPlant::step(double dt_s) {
  stepper_.advance(dt_s);
  plant_.step(dt_s, stepper_.trueU());
  bar02_.advance(plant_.timeS(), plant_.topDepthM(), sim_.water.temperature_c);
  if (plant_.iceArmed()) min_top_ = std::min(min_top_, plant_.topDepthM());
}

void ControlPlant::warmUpSensor() {
  plant_.setHeld(true);
  for (int i = 0; i < 200; ++i) step(0.001);
  plant_.setHeld(false);
}

uint32_t ControlPlant::iceContacts() const {
  uint32_t n = 0;
  for (const fs::sim::ContactEvent& c : plant_.contacts()) n += c.surface == fs::sim::ContactSurface::Ice;
  return n;
}

fs::control::ControlInput firmwareInput(ControlPlant& plant, float target_bottom_m) {
  float mbar = 0.0f;
  float temp = 0.0f;
  fs::control::ControlInput in{};
  in.now_s = static_cast<float>(plant.time());
  in.depth_valid = plant.pressure().read(mbar, temp);
  in.depth_bottom_m = in.depth_valid
                          ? static_cast<float>((mbar - plant.atmosphereMbar()) * 100.0 /
                                                   (config::WATER_DENSITY_FRESH * config::GRAVITY) +
                                               config::SENSOR_TO_BOTTOM_M)
                          : 0.0f;
  in.target_bottom_m = target_bottom_m;
  in.u_actual = config::motorPosToU(plant.stepper().position());
  return in;
}

float controlTick(ControlPlant& plant, fs::control::DepthController& controller, float target_bottom_m) {
  const float u = controller.update(firmwareInput(plant, target_bottom_m));
  plant.stepper().moveTo(config::uToMotorPos(u));
  const int steps = static_cast<int>(config::PID_PERIOD_MS);  // 1 ms physics, as float-sim
  for (int i = 0; i < steps; ++i) plant.step(0.001);
  return u;
}

}  // namespace fs::test
