#include "board/vl53l7cx_frame.h"

namespace fs::board {

namespace {
constexpr uint8_t kStatusValid = 5;
constexpr uint8_t kStatusValidMerged = 9;  // valid with a large pulse (merged target)
constexpr uint8_t kZones = 16;             // 4x4
}  // namespace

bool centralMinimumMm(const VL53L7CX_ResultsData& frame, uint16_t zone_mask, uint16_t raw_offset_mm,
                      uint16_t& distance_mm) {
  bool found = false;
  int16_t best = 0;
  for (uint8_t zone = 0; zone < kZones; ++zone) {
    if ((zone_mask & (1u << zone)) == 0 || frame.nb_target_detected[zone] == 0) continue;
    const unsigned idx = zone * VL53L7CX_NB_TARGET_PER_ZONE;  // first target of the zone
    const uint8_t status = frame.target_status[idx];
    const int16_t d = frame.distance_mm[idx];
    if ((status != kStatusValid && status != kStatusValidMerged) || d <= 0) continue;
    if (!found || d < best) best = d;
    found = true;
  }
  if (!found) return false;
  distance_mm = best > raw_offset_mm ? static_cast<uint16_t>(best - raw_offset_mm) : 0;
  return true;
}

}  // namespace fs::board
