// ESPA's runtime settings. The mission profile, company number, controller, surface offset and the
// descriptive geometry are fields of the float profile (float_profile.h), persisted as one record
// (profile_store.h); PID gains and the test speed are RAM-only like the seed's ("persists until the
// next reboot"); Auto Mode is off at every boot so a reboot on deck never arms an autonomous dive.
#pragma once

#include <cstdint>

#include "config.h"
#include "hal/storage.h"

namespace fs::espa {

struct MissionProfile {
  int32_t count;
  float deep_bottom_m;  // deep hold target, bottom of the float
  float shallow_top_m;  // shallow hold target, top of the float
  float tolerance_m;
  float hold_s;
  float descent_timeout_s;  // descent + deep hold
  float ascent_timeout_s;   // ascent + shallow hold
};

MissionProfile defaultProfile();
// True when valid; otherwise false and `err` says why (e.g. the shallow band overlaps the deep band, for
// a float of `float_length_m`: the profile's own, CASCADE_SET float_length_m).
bool checkProfile(const MissionProfile& p, char* err, size_t cap,
                  float float_length_m = static_cast<float>(config::FLOAT_LENGTH_M));

struct Settings {
  MissionProfile profile = defaultProfile();
  char company[16] = {};
  // The seed PID cannot leave the surface unless its neutral guess is trimmed per float (docs/physics.md
  // section 4); the cascade estimates the neutral point itself, so it flies by default.
  char controller[16] = "cascade";
  float surface_offset_m = 0;
  // Not used by the controller; recorded with the profile for the fit, the judges and the records.
  float hull_diameter_m = 0;
  float syringe_ml = 0;  // one syringe (two are fitted)
  uint16_t test_freq_hz = 0;
  bool auto_mode = false;
  bool debug = false;
  bool time_synced = false;
  uint64_t sync_unix_ms = 0;
  uint32_t sync_local_ms = 0;

  Settings();
  // The keys an older firmware (before the float profile) wrote; true when any was found. Read once,
  // to migrate them into the first profile record.
  bool loadLegacy(hal::KeyValueStore& kv);
  // UTC now in ms, or 0 when never synced.
  uint64_t utcMs(uint32_t now_ms) const;
};

}  // namespace fs::espa
