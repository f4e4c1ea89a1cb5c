// Reduces one VL53L7CX 4x4 frame to the syringe distance the core uses (kept apart from the driver
// adapter so it is tested on the host).
#pragma once

#include <vl53l7cx_class.h>

#include <cstdint>

namespace fs::board {

// The minimum distance over the zones in `zone_mask` (bit n = zone n of 16) whose first target is
// valid: nb_target_detected > 0, target_status 5 (valid) or 9 (valid, merged pulse), distance > 0;
// then minus `raw_offset_mm`, floored at 0. false when no zone qualifies.
bool centralMinimumMm(const VL53L7CX_ResultsData& frame, uint16_t zone_mask, uint16_t raw_offset_mm,
                      uint16_t& distance_mm);

}  // namespace fs::board
