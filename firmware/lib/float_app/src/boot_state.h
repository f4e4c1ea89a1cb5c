// What ESPA keeps in NVS to boot safely after a reset under water: the last surface zero of the
// Bar02 and a checkpoint of the mission in flight (profile and phase, rewritten at each phase
// change, about ten writes a mission, cleared when the mission ends). The boot compares the pressure
// it measures with the stored zero: far above it means the float is under water, where the normal
// boot (re-zero here, home the syringe to u = 0) would make it rise blindly into the ice.
#pragma once

#include <cstdint>

#include "hal/storage.h"

namespace fs::espa {

struct MissionCheckpoint {
  bool active = false;
  uint16_t mission = 0;
  uint8_t profile = 1;
  uint8_t phase = 0;  // mission::Phase
  bool autonomous = false;
  float zero_mbar = 0;  // the surface zero the mission's depths were measured against
  float neutral = -1;   // the cascade's learned neutral point (< 0: nothing learned yet)
};

// Above the stored zero by more than this at boot: under water. In a mission a small excess is
// enough (the float left the surface); without one only a clear depth counts, because the weather
// or another venue's altitude can move a days-old zero by a few tens of mbar.
inline constexpr float kSubmergedInMissionMbar = 15.0f;  // ~0.15 m of water over the port
inline constexpr float kSubmergedMbar = 50.0f;           // ~0.5 m

class BootState {
 public:
  explicit BootState(hal::KeyValueStore& kv) : kv_(kv) {}

  float surfaceZeroMbar();  // 0 when never stored
  void saveSurfaceZero(float mbar);
  bool checkpoint(MissionCheckpoint& out);  // false when no mission was in flight
  void saveCheckpoint(const MissionCheckpoint& cp);
  void clearCheckpoint();

 private:
  hal::KeyValueStore& kv_;
};

}  // namespace fs::espa
