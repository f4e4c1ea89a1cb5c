#include "settings.h"

#include <cstdio>
#include <cstring>

#include "config.h"
#include "protocol/safe_text.h"

namespace fs::espa {
namespace {
constexpr const char* kProfileKey = "profile";
constexpr const char* kCompanyKey = "company";
constexpr const char* kControllerKey = "controller";
constexpr uint32_t kProfileMagic = 0x50464C31;  // "PFL1"

struct StoredProfile {
  uint32_t magic;
  MissionProfile profile;
};
}  // namespace

MissionProfile defaultProfile() {
  return MissionProfile{config::PROFILE_COUNT,
                        static_cast<float>(config::DEEP_TARGET_BOTTOM_M),
                        static_cast<float>(config::SHALLOW_TARGET_TOP_M),
                        static_cast<float>(config::DEPTH_TOLERANCE_M),
                        static_cast<float>(config::HOLD_S),
                        static_cast<float>(config::DESCENT_TIMEOUT_S),
                        static_cast<float>(config::ASCENT_TIMEOUT_S)};
}

bool checkProfile(const MissionProfile& p, char* err, size_t cap, float float_length_m) {
  const char* why = nullptr;
  // The shallow band (top reference) must lie wholly above the deep band (bottom reference).
  const float shallow_bottom = p.shallow_top_m + float_length_m;
  if (p.count < 1 || p.count > 10) {
    why = "count must be 1..10";
  } else if (!(p.tolerance_m > 0.0f)) {
    why = "tolerance must be positive";
  } else if (!(p.hold_s > 0.0f)) {
    why = "hold must be positive";
  } else if (shallow_bottom + p.tolerance_m >= p.deep_bottom_m - p.tolerance_m) {
    why =
        "shallow band overlaps the deep band (shallow_top_m + float length + 2 tolerance must be below "
        "deep_bottom_m)";
  } else if (p.descent_timeout_s <= p.hold_s || p.ascent_timeout_s <= p.hold_s) {
    why = "timeouts must exceed hold_s";
  }
  if (why == nullptr) return true;
  if (cap > 0) std::snprintf(err, cap, "%s", why);
  return false;
}

namespace {
float contractDefault(const char* name) {
  for (const profile::Field& f : profile::kFields) {
    if (std::strcmp(f.name, name) == 0) return static_cast<float>(f.default_number);
  }
  return 0.0f;
}
}  // namespace

Settings::Settings() {
  std::snprintf(company, sizeof company, "%s", config::COMPANY_NUMBER);
  surface_offset_m = static_cast<float>(config::SURFACE_TARGET_OFFSET_M);
  hull_diameter_m = contractDefault("hull_diameter_m");
  syringe_ml = contractDefault("syringe_ml");
  test_freq_hz = static_cast<uint16_t>(config::TEST_FREQ_MAX);
}

bool Settings::loadLegacy(hal::KeyValueStore& kv) {
  bool found = false;
  StoredProfile sp{};
  if (kv.get(kProfileKey, &sp, sizeof sp) == sizeof sp && sp.magic == kProfileMagic &&
      checkProfile(sp.profile, nullptr, 0)) {
    profile = sp.profile;
    found = true;
  }
  char c[sizeof company] = {};
  const size_t n = kv.get(kCompanyKey, c, sizeof c - 1);
  // Stored by an older firmware that did not check the charset: such a name would break every
  // packet that carries it, so the default stays.
  bool company_ok = n > 0 && n < sizeof company;
  for (size_t i = 0; company_ok && i < n; ++i) company_ok = protocol::isTextParamChar(c[i]);
  if (company_ok) {
    c[n] = '\0';
    std::snprintf(company, sizeof company, "%s", c);
    found = true;
  }
  char k[sizeof controller] = {};
  const size_t m = kv.get(kControllerKey, k, sizeof k - 1);
  if (m > 0 && m < sizeof controller) {
    k[m] = '\0';
    std::snprintf(controller, sizeof controller, "%s", k);
    found = true;
  }
  return found;
}

uint64_t Settings::utcMs(uint32_t now_ms) const {
  if (!time_synced) return 0;
  return sync_unix_ms + static_cast<uint32_t>(now_ms - sync_local_ms);
}

}  // namespace fs::espa
