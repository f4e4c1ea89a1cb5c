#include "control/cascade_params.h"

#include <cstdio>
#include <cstring>

namespace fs::control {

namespace {

// The names, ranges and order come from the contract (float_profile's CASCADE_SET fields,
// contract_gen.h FS_CASCADE_PARAMS); names are at most 15 characters, the text slot of CASCADE_SET.
#define FS_CASCADE_SPEC(name, member, min, max, def) {name, &CascadeParams::member, min, max},
constexpr CascadeParamSpec kSpecs[] = {FS_CASCADE_PARAMS(FS_CASCADE_SPEC)};
#undef FS_CASCADE_SPEC

}  // namespace

const CascadeParamSpec* cascadeParamSpecs(std::size_t& count) {
  count = sizeof(kSpecs) / sizeof(kSpecs[0]);
  return kSpecs;
}

const CascadeParamSpec* findCascadeParam(const char* name) {
  if (name == nullptr) return nullptr;
  for (const CascadeParamSpec& spec : kSpecs) {
    if (std::strcmp(spec.name, name) == 0) return &spec;
  }
  return nullptr;
}

bool validateCascadeParams(const CascadeParams& params, char* err, std::size_t cap) {
  for (const CascadeParamSpec& spec : kSpecs) {
    const float value = params.*spec.field;
    // Written so that NaN fails too.
    if (!(value >= spec.min && value <= spec.max)) {
      std::snprintf(err, cap, "%s=%g out of range: valid %g..%g", spec.name, static_cast<double>(value),
                    static_cast<double>(spec.min), static_cast<double>(spec.max));
      return false;
    }
  }
  if (!(params.u_min < params.u_max)) {
    std::snprintf(err, cap, "u_min=%g must be below u_max=%g", static_cast<double>(params.u_min),
                  static_cast<double>(params.u_max));
    return false;
  }
  if (params.supervisor_enabled != 0.0f && params.supervisor_enabled != 1.0f) {
    std::snprintf(err, cap, "supervisor_on=%g: valid 0 (off) or 1 (on)",
                  static_cast<double>(params.supervisor_enabled));
    return false;
  }
  return true;
}

}  // namespace fs::control
