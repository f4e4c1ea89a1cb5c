// The float's JSON packets other than log replays: the pre-descent packet (also logged as the
// mission's first row) and the live snapshot.
#pragma once

#include <cstdint>

#include "context.h"

namespace fs::espa {

// Logs the pre-descent row, sends its JSON packet and the human line, e.g.
// `EX01 0:00:12 FLOAT 101.3 kpa 0.00 meters` (UTC instead of FLOAT once TIME_SYNC was received).
// Returns the ticket of the JSON packet.
uint32_t sendPreDescent(Context& ctx, uint32_t mission_start_ms);

// {"type":"live",...}: company, time since boot, pressure, top depth (the judge frame at the
// surface), phase, raw sensor depth, bottom depth, syringe u, TOF, homed, battery.
void formatLivePacket(Context& ctx, const char* phase, char* out, unsigned cap);

}  // namespace fs::espa
