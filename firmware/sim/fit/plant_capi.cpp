#include "plant_capi.h"

#include <cmath>

#include "config.h"
#include "sim/plant.h"

namespace {

bool finiteParams(const fs_plant_params& p) {
  const double v[] = {p.length_m,
                      p.diameter_m,
                      p.volume_full_m3,
                      p.mass_kg,
                      p.compression_m3_per_m,
                      p.air_volume_m3,
                      p.drag_coefficient,
                      p.added_mass_coefficient,
                      p.linear_drag_n_s_per_m,
                      p.syringe_volume_m3,
                      p.water_density_kg_m3,
                      p.water_temperature_c,
                      p.atmosphere_mbar,
                      p.pool_depth_m};
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return p.length_m > 0 && p.diameter_m > 0 && p.volume_full_m3 > 0 && p.mass_kg > 0 &&
         p.syringe_volume_m3 > 0 && p.water_density_kg_m3 > 0;
}

fs::sim::SimParams simParams(const fs_plant_params& p) {
  fs::sim::SimParams s;
  s.hull.length_m = p.length_m;
  s.hull.diameter_m = p.diameter_m;
  s.hull.volume_full_m3 = p.volume_full_m3;
  s.hull.mass_kg = p.mass_kg;
  s.hull.compression_m3_per_m = p.compression_m3_per_m;
  s.hull.air_volume_m3 = p.air_volume_m3;
  s.hull.initial_temperature_c = p.water_temperature_c;  // no thermal drift in a fitted float
  s.hydro.drag_coefficient = p.drag_coefficient;
  s.hydro.added_mass_coefficient = p.added_mass_coefficient;
  s.hydro.linear_drag_n_s_per_m = p.linear_drag_n_s_per_m;
  s.hydro.current_sigma_m_s = 0.0;
  s.actuator.syringe_volume_m3 = p.syringe_volume_m3;
  s.water.density_kg_m3 = p.water_density_kg_m3;
  s.water.temperature_c = p.water_temperature_c;
  s.water.reference_temperature_c = p.water_temperature_c;
  s.water.atmosphere_mbar = p.atmosphere_mbar;
  s.pool.depth_m = p.pool_depth_m;
  s.pool.ice_enabled = false;
  s.pool.held_until_mission = false;
  return s;
}

fs::sim::Plant makePlant(const fs_plant_params& p) {
  return fs::sim::Plant(simParams(p), fs::sim::Rng(1, 1));
}

}  // namespace

extern "C" {

int fs_plant_abi(void) {
  return FS_PLANT_ABI;
}

int fs_plant_simulate(const fs_plant_params* p, double dt_s, size_t n, const double* t_s, const double* u,
                      const int* segment, size_t n_segments, const double* z0_top, const double* v0,
                      double* out_top, double* out_v) {
  if (p == nullptr || !finiteParams(*p) || !(dt_s > 0.0 && dt_s <= 0.1)) return -1;
  if (n > 0 && (t_s == nullptr || u == nullptr || segment == nullptr || out_top == nullptr)) return -1;
  if (n_segments > 0 && (z0_top == nullptr || v0 == nullptr)) return -1;
  fs::sim::Plant plant = makePlant(*p);
  int current = -1;
  for (size_t i = 0; i < n; ++i) {
    const int k = segment[i];
    if (k < 0 || static_cast<size_t>(k) >= n_segments) return -1;
    if (k != current) {
      current = k;
      plant.setState(z0_top[k], v0[k]);
    } else {
      const double span = t_s[i] - t_s[i - 1];
      if (!(span > 0.0)) return -1;
      const int steps = static_cast<int>(std::ceil(span / dt_s - 1e-9));
      const double h = span / steps;
      for (int s = 0; s < steps; ++s) {
        const double f = (s + 0.5) / steps;  // u at the middle of the step
        plant.step(h, u[i - 1] + (u[i] - u[i - 1]) * f);
      }
    }
    out_top[i] = plant.topDepthM();
    if (out_v != nullptr) out_v[i] = plant.velocityMS();
  }
  return 0;
}

double fs_plant_neutral_u(const fs_plant_params* p, double top_depth_m) {
  if (p == nullptr || !finiteParams(*p)) return NAN;
  return makePlant(*p).neutralU(top_depth_m);
}

double fs_plant_trim_mass(const fs_plant_params* p, double top_depth_m, double u) {
  if (p == nullptr || !finiteParams(*p)) return NAN;
  return p->mass_kg - makePlant(*p).netDownForceN(top_depth_m, u) / fs::config::GRAVITY;
}

double fs_plant_kb_mps2(const fs_plant_params* p) {
  if (p == nullptr || !finiteParams(*p)) return NAN;
  const fs::sim::Plant plant = makePlant(*p);
  return plant.density() * fs::config::GRAVITY * p->syringe_volume_m3 / plant.totalMassKg();
}

double fs_plant_drag_per_m(const fs_plant_params* p) {
  if (p == nullptr || !finiteParams(*p)) return NAN;
  const fs::sim::Plant plant = makePlant(*p);
  const double area = 3.141592653589793 * p->diameter_m * p->diameter_m / 4.0;
  return 0.5 * plant.density() * p->drag_coefficient * area / plant.totalMassKg();
}

}  // extern "C"
