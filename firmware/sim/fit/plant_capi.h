// A C API over float-sim's plant (firmware/lib/pool_model) for the station's fit: the least-squares
// loop replays a recorded piston trace through the very Plant float-sim and ESPA's HIL mode fly,
// in-process (ctypes), thousands of times per fit. Plain structs and arrays only; no allocation
// crosses the boundary. Depth is of the float's top, positive down; u is the syringe fill fraction.
#pragma once

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FS_PLANT_ABI 1

// The plant's physical parameters a fit can vary (the rest are float-sim's defaults: no thermal
// drift, no current, no ice; the floor at pool_depth_m).
typedef struct {
  double length_m;
  double diameter_m;
  double volume_full_m3;  // displaced volume with the syringes full (u = 1), at the surface
  double mass_kg;
  double compression_m3_per_m;  // (dV/dz)_hull, < 0
  double air_volume_m3;         // trapped air at the surface (Boyle)
  double drag_coefficient;
  double added_mass_coefficient;
  double linear_drag_n_s_per_m;
  double syringe_volume_m3;  // full stroke
  double water_density_kg_m3;
  double water_temperature_c;
  double atmosphere_mbar;
  double pool_depth_m;
} fs_plant_params;

int fs_plant_abi(void);

// Replays u(t) through the plant in steps of dt_s. Samples are in time order; samples with the same
// segment id form one contiguous window: at its first sample the state is set to (z0_top[k], v0[k]),
// then the plant runs to each later sample with u interpolated linearly between samples. Writes the
// top depth at every sample to out_top (and the velocity to out_v when it is not NULL).
// Returns 0, or -1 for bad arguments (a segment id outside [0, n_segments), non-increasing time
// within a segment, dt outside (0, 0.1] s, a non-finite parameter).
int fs_plant_simulate(const fs_plant_params* p, double dt_s, size_t n, const double* t_s, const double* u,
                      const int* segment, size_t n_segments, const double* z0_top, const double* v0,
                      double* out_top, double* out_v);

// u of neutral buoyancy with the top at top_depth_m (may fall outside [0, 1]).
double fs_plant_neutral_u(const fs_plant_params* p, double top_depth_m);
// The dry mass that makes the float neutral at u with the top at top_depth_m.
double fs_plant_trim_mass(const fs_plant_params* p, double top_depth_m, double u);
// Acceleration of a full stroke rho g dV / (m + m_a), and quadratic drag 1/2 rho C_d A / (m + m_a):
// the cascade controller's kb_mps2 and drag_per_m for this float.
double fs_plant_kb_mps2(const fs_plant_params* p);
double fs_plant_drag_per_m(const fs_plant_params* p);

#ifdef __cplusplus
}
#endif
