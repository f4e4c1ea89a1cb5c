#include "sim/params.h"

namespace fs::sim {

namespace {
constexpr double kPi = 3.141592653589793;
constexpr double kFreshAt25 = 997.07;  // kg/m^3 (docs/physics.md §3)
constexpr double kSaltAt25 = 1023.3;   // 35 PSU seawater
}  // namespace

const char* faultName(FaultKind kind) {
  switch (kind) {
    case FaultKind::LinkDrop:
      return "link_drop";
    case FaultKind::SerialClose:
      return "serial_close";
    case FaultKind::EspaReset:
      return "espa_reset";
    case FaultKind::PressureStick:
      return "pressure_stick";
    case FaultKind::LoseSteps:
      return "lose_steps";
    case FaultKind::BatterySag:
      return "battery_sag";
    case FaultKind::PressureInvalid:
      return "pressure_invalid";
    case FaultKind::TofDropout:
      return "tof_dropout";
    case FaultKind::Retrieve:
      return "retrieve";
    case FaultKind::ProfilePowerCut:
      return "profile_power_cut";
  }
  return "?";
}

bool parseFaultKind(const std::string& name, FaultKind& out) {
  for (FaultKind k :
       {FaultKind::LinkDrop, FaultKind::SerialClose, FaultKind::EspaReset, FaultKind::PressureStick,
        FaultKind::LoseSteps, FaultKind::BatterySag, FaultKind::PressureInvalid, FaultKind::TofDropout,
        FaultKind::Retrieve, FaultKind::ProfilePowerCut}) {
    if (name == faultName(k)) {
      out = k;
      return true;
    }
  }
  return false;
}

double SimParams::waterDensity() const {
  if (water.density_kg_m3 > 0.0) return water.density_kg_m3;
  const double at25 = water.kind == "salt" ? kSaltAt25 : kFreshAt25;
  return at25 + water.density_per_k * (water.temperature_c - 25.0);
}

double SimParams::frontalArea() const {
  return kPi * hull.diameter_m * hull.diameter_m / 4.0;
}

}  // namespace fs::sim
