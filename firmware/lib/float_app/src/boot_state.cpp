#include "boot_state.h"

#include <cmath>

namespace fs::espa {
namespace {
constexpr const char* kZeroKey = "zero";
constexpr const char* kCheckpointKey = "mrun";
constexpr uint32_t kZeroMagic = 0x5A45524F;        // "ZERO"
constexpr uint32_t kCheckpointMagic = 0x4D52554E;  // "MRUN"
constexpr float kZeroRewriteMbar = 0.5f;           // spare the flash: the weather moves it slowly

struct StoredZero {
  uint32_t magic;
  float mbar;
};

struct StoredCheckpoint {
  uint32_t magic;
  uint16_t mission;
  uint8_t profile;
  uint8_t phase;
  uint8_t active;
  uint8_t autonomous;
  float zero_mbar;
  float neutral;
};
}  // namespace

float BootState::surfaceZeroMbar() {
  StoredZero z{};
  if (kv_.get(kZeroKey, &z, sizeof z) != sizeof z || z.magic != kZeroMagic || !std::isfinite(z.mbar))
    return 0;
  return z.mbar;
}

void BootState::saveSurfaceZero(float mbar) {
  const float old = surfaceZeroMbar();
  if (old > 0 && std::fabs(old - mbar) < kZeroRewriteMbar) return;
  const StoredZero z{kZeroMagic, mbar};
  kv_.put(kZeroKey, &z, sizeof z);
}

bool BootState::checkpoint(MissionCheckpoint& out) {
  StoredCheckpoint s{};
  if (kv_.get(kCheckpointKey, &s, sizeof s) != sizeof s || s.magic != kCheckpointMagic || s.active == 0 ||
      !std::isfinite(s.zero_mbar))
    return false;
  out.active = true;
  out.mission = s.mission;
  out.profile = s.profile;
  out.phase = s.phase;
  out.autonomous = s.autonomous != 0;
  out.zero_mbar = s.zero_mbar;
  out.neutral = std::isfinite(s.neutral) ? s.neutral : -1.0f;
  return true;
}

void BootState::saveCheckpoint(const MissionCheckpoint& cp) {
  const StoredCheckpoint s{kCheckpointMagic, cp.mission, cp.profile,
                           cp.phase,         1,          cp.autonomous ? uint8_t{1} : uint8_t{0},
                           cp.zero_mbar,     cp.neutral};
  kv_.put(kCheckpointKey, &s, sizeof s);
}

void BootState::clearCheckpoint() {
  StoredCheckpoint s{};
  s.magic = kCheckpointMagic;
  kv_.put(kCheckpointKey, &s, sizeof s);
}

}  // namespace fs::espa
