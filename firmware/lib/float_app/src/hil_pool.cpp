#include "hil_pool.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

#include "config.h"

namespace fs::espa {
namespace {

const HilKey kKeys[] = {
    {"neutral_u", &HilConfig::neutral_u, 0.05f, 0.95f, "u of neutral buoyancy, top at 1.5 m"},
    {"pool_depth_m", &HilConfig::pool_depth_m, 1.0f, 10.0f, "depth of the floor"},
    {"drag_coefficient", &HilConfig::drag_coefficient, 0.1f, 5.0f, "axial C_d"},
    {"syringe_ml", &HilConfig::syringe_ml, 2.0f, 300.0f, "full-stroke syringe volume"},
    {"air_ml", &HilConfig::air_ml, 0.0f, 20.0f, "trapped air at the surface"},
    {"ice", &HilConfig::ice, 0.0f, 1.0f, "1: ice sheet at the surface after the first dive"},
    {"radio_off_under_water", &HilConfig::radio_off_under_water, 0.0f, 1.0f,
     "1: no radio while the simulated antenna is submerged"},
};
constexpr size_t kKeyCount = sizeof kKeys / sizeof kKeys[0];

// The reference firmware's positionals and what they may be.
struct RefLimit {
  const char* name;
  float min, max;
};
constexpr RefLimit kRefLimits[4] = {{"uNeutral", 0.05f, 0.95f},
                                    {"accelGain", 0.005f, 0.5f},
                                    {"dragQuad", 0.05f, 10.0f},
                                    {"poolDepth", 1.0f, 10.0f}};

bool parseNumber(const char* s, size_t len, float& out) {
  char tmp[24];
  if (len == 0 || len >= sizeof tmp) return false;
  for (size_t i = 0; i < len; ++i) {  // decimal only: strtof would also take hex, inf and nan
    const char c = s[i];
    if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E')) return false;
  }
  std::memcpy(tmp, s, len);
  tmp[len] = '\0';
  char* end = nullptr;
  const float v = std::strtof(tmp, &end);
  if (end != tmp + len || !std::isfinite(v)) return false;
  out = v;
  return true;
}

void listKeys(char* out, size_t cap) {
  size_t n = 0;
  out[0] = '\0';
  for (size_t i = 0; i < kKeyCount && n < cap; ++i) {
    const int m = std::snprintf(out + n, cap - n, "%s%s [%g, %g]", i == 0 ? "" : ", ", kKeys[i].name,
                                static_cast<double>(kKeys[i].min), static_cast<double>(kKeys[i].max));
    if (m < 0) return;
    n += static_cast<size_t>(m);
  }
}

struct Token {
  const char* p;
  size_t len;
};

size_t tokenize(const char* s, Token* out, size_t cap) {
  size_t n = 0;
  while (*s != '\0') {
    while (*s == ' ' || *s == '\t') ++s;
    if (*s == '\0') break;
    const char* start = s;
    while (*s != '\0' && *s != ' ' && *s != '\t') ++s;
    if (n == cap) return cap + 1;
    out[n++] = Token{start, static_cast<size_t>(s - start)};
  }
  return n;
}

}  // namespace

const HilKey* hilKeys(size_t& count) {
  count = kKeyCount;
  return kKeys;
}

HilPool::HilPool() : plant_(params_, sim::Rng(1, sim::streamId("hil"))) {
  rebuild();
}

void HilPool::rebuild() {
  // In place: the parameters are assigned field by field and the plant is re-constructed where it
  // lives (SimParams' strings stay short, its fault list empty): no heap, no big temporary.
  params_.pool.depth_m = cfg_.pool_depth_m;
  params_.pool.ice_enabled = cfg_.ice >= 0.5f;
  params_.pool.held_until_mission = true;
  params_.hydro.drag_coefficient = cfg_.drag_coefficient;
  params_.actuator.syringe_volume_m3 = cfg_.syringe_ml * 1e-6;
  params_.hull.air_volume_m3 = cfg_.air_ml * 1e-6;
  params_.hull.initial_temperature_c = params_.water.temperature_c;  // a dry bench: no thermal drift
  for (int pass = 0; pass < 2; ++pass) {
    plant_.~Plant();
    new (&plant_) sim::Plant(params_, sim::Rng(1, sim::streamId("hil")));
    // Trim the dry mass so that neutral_u is neutral at the reference depth (V_sub is mass-free).
    if (pass == 0)
      params_.hull.mass_kg = plant_.density() * plant_.displacedVolumeM3(kNeutralRefDepthM, cfg_.neutral_u);
  }
  plant_.setHeld(true);
  plant_.allowIce();  // the sheet still only arms once the float has dived below 0.5 m
}

void HilPool::configure(const HilConfig& cfg) {
  cfg_ = cfg;
  rebuild();
}

void HilPool::start(uint32_t now_ms, float surface_mbar) {
  rebuild();
  surface_mbar_ = surface_mbar;
  last_ms_ = now_ms;
  lag_ms_ = 0;
  steps_ = 0;
  active_ = true;
}

double HilPool::uFromPosition(int32_t stepper_position) {
  // The physical fill fraction of the reported position (float-sim's SimStepper::trueU).
  const double steps =
      config::MOTOR_INVERT_LOGICAL ? -static_cast<double>(stepper_position) : stepper_position;
  const double u = steps / config::STEPS_PER_MM / config::TRAVEL_MM;
  return u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
}

void HilPool::advance(uint32_t now_ms, int32_t stepper_position) {
  if (!active_) return;
  position_ = stepper_position;
  uint32_t due = (now_ms - last_ms_) / kStepMs;
  last_ms_ += due * kStepMs;
  if (due > kMaxStepsPerTick) {
    lag_ms_ += (due - kMaxStepsPerTick) * kStepMs;
    due = kMaxStepsPerTick;
  }
  const double u = uFromPosition(stepper_position);
  const double dt = kStepMs * 1e-3;
  for (uint32_t i = 0; i < due; ++i) plant_.step(dt, u);
  steps_ += due;
}

double HilPool::pressureMbar() const {
  const double port = plant_.topDepthM() + params_.pressure.port_below_top_m;
  return surface_mbar_ + plant_.density() * config::GRAVITY * (port > 0.0 ? port : 0.0) / 100.0;
}

double HilPool::samplePressureMbar() {
  double mbar = pressureMbar() + noise_.normal(params_.pressure.noise_mbar);
  const double q = params_.pressure.quantum_mbar;
  if (q > 0.0) mbar = std::round(mbar / q) * q;
  return mbar;
}

double HilPool::antennaClearanceM() const {
  return params_.radio.antenna_above_top_m - plant_.topDepthM();
}

bool HilPool::radioBlocked() const {
  return active_ && cfg_.radio_off_under_water >= 0.5f && antennaClearanceM() < 0.0;
}

double HilPool::accelGain() const {
  return plant_.density() * config::GRAVITY * params_.actuator.syringe_volume_m3 / plant_.totalMassKg();
}

double HilPool::dragQuad() const {
  return 0.5 * plant_.density() * params_.hydro.drag_coefficient * params_.frontalArea() /
         plant_.totalMassKg();
}

bool HilPool::parseConfig(const char* args, HilConfig& cfg, char* err, size_t cap) const {
  Token tok[12];
  const size_t n = tokenize(args, tok, 12);
  char keys[400];
  listKeys(keys, sizeof keys);
  if (n == 0 || n > 12) {
    std::snprintf(err, cap,
                  "needs <uNeutral> <accelGain> <dragQuad> <poolDepth> or key=value pairs; keys: %s", keys);
    return false;
  }
  HilConfig next = cfg_;
  const bool named = std::memchr(tok[0].p, '=', tok[0].len) != nullptr;
  if (!named) {
    if (n != 4) {
      std::snprintf(err, cap,
                    "takes 4 positionals <uNeutral> <accelGain> <dragQuad> <poolDepth> (got %zu) or "
                    "key=value pairs; keys: %s",
                    n, keys);
      return false;
    }
    float v[4];
    for (size_t i = 0; i < 4; ++i) {
      if (std::memchr(tok[i].p, '=', tok[i].len) != nullptr || !parseNumber(tok[i].p, tok[i].len, v[i]) ||
          v[i] < kRefLimits[i].min || v[i] > kRefLimits[i].max) {
        std::snprintf(err, cap, "%s=\"%.*s\" is not a number in [%g, %g]", kRefLimits[i].name,
                      static_cast<int>(tok[i].len < 20 ? tok[i].len : 20), tok[i].p,
                      static_cast<double>(kRefLimits[i].min), static_cast<double>(kRefLimits[i].max));
        return false;
      }
    }
    // The reference's z'' = accelGain (u - uNeutral) - dragQuad v|v| in our model's terms (docs/hil.md):
    // accelGain = rho g V_syr / (m + m_a), dragQuad = rho C_d A / (2 (m + m_a)), with the dry mass m
    // trimmed so that uNeutral is neutral at 1.5 m: m = rho (V_sub(1.5 m, u = 1) + V_syr (1 - uNeutral)).
    const double rho = plant_.density();
    const double g = config::GRAVITY;
    const double full = plant_.displacedVolumeM3(kNeutralRefDepthM, 1.0);
    const double added = params_.hydro.added_mass_coefficient * rho * params_.hull.volume_full_m3;
    const double a = v[1], un = v[0];
    const double syr = a * (rho * full + added) / (rho * (g - a * (1.0 - un)));
    const double total = rho * (full + syr * (1.0 - un)) + added;
    const double cd = 2.0 * v[2] * total / (rho * params_.frontalArea());
    next.neutral_u = v[0];
    next.syringe_ml = static_cast<float>(syr * 1e6);
    next.drag_coefficient = static_cast<float>(cd);
    next.pool_depth_m = v[3];
    for (const HilKey* k : {&kKeys[2], &kKeys[3]}) {
      const float x = next.*(k->field);
      if (x < k->min || x > k->max) {
        std::snprintf(err, cap, "accelGain %g and dragQuad %g give %s=%g, outside [%g, %g]",
                      static_cast<double>(v[1]), static_cast<double>(v[2]), k->name, static_cast<double>(x),
                      static_cast<double>(k->min), static_cast<double>(k->max));
        return false;
      }
    }
    cfg = next;
    return true;
  }
  for (size_t i = 0; i < n; ++i) {
    const char* eq = static_cast<const char*>(std::memchr(tok[i].p, '=', tok[i].len));
    const size_t klen = eq != nullptr ? static_cast<size_t>(eq - tok[i].p) : tok[i].len;
    const HilKey* key = nullptr;
    for (const HilKey& k : kKeys)
      if (std::strlen(k.name) == klen && std::strncmp(k.name, tok[i].p, klen) == 0) key = &k;
    if (eq == nullptr || key == nullptr) {
      std::snprintf(err, cap, "\"%.*s\": %s; valid keys: %s",
                    static_cast<int>(tok[i].len < 32 ? tok[i].len : 32), tok[i].p,
                    eq == nullptr ? "expected key=value" : "unknown key", keys);
      return false;
    }
    float v = 0;
    const size_t vlen = tok[i].len - klen - 1;
    if (!parseNumber(eq + 1, vlen, v) || v < key->min || v > key->max) {
      std::snprintf(err, cap, "%s=\"%.*s\" is not a number in [%g, %g] (%s)", key->name,
                    static_cast<int>(vlen < 20 ? vlen : 20), eq + 1, static_cast<double>(key->min),
                    static_cast<double>(key->max), key->what);
      return false;
    }
    next.*(key->field) = v;
  }
  cfg = next;
  return true;
}

bool HilPressure::read(float& pressure_mbar, float& temperature_c) {
  float mbar = 0, temp = 0;
  real_ok_ = real_.read(mbar, temp);
  if (real_ok_) real_mbar_ = mbar;
  if (!pool_.active()) {
    pressure_mbar = mbar;
    temperature_c = temp;
    return real_ok_;
  }
  pressure_mbar = static_cast<float>(pool_.samplePressureMbar());
  temperature_c = real_ok_ ? temp : 25.0f;
  return true;
}

bool HilRadio::send(const uint8_t* data, size_t len) {
  swallowed_ = pool_.radioBlocked();
  if (swallowed_) return true;  // into the water: queued, never acknowledged
  return real_.send(data, len);
}

hal::SendResult HilRadio::sendResult() const {
  return swallowed_ ? hal::SendResult::Failed : real_.sendResult();
}

size_t HilRadio::receive(uint8_t* buf, size_t cap) {
  if (!pool_.radioBlocked()) return real_.receive(buf, cap);
  while (real_.receive(buf, cap) > 0) {
  }
  return 0;
}

}  // namespace fs::espa
