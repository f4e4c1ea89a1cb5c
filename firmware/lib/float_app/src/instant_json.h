// The JSON data packets two instant commands answer with: PROFILE_GET's one packet and CASCADE_GET's
// parameter list (paced and retried like any data, rather than 27 log lines that would overflow the
// radio queue).
#pragma once

#include <cstddef>

#include "context.h"

namespace fs::espa {

// {"type":"profile","count":...,"company_number":"...","float_length_m":...}; float_length_m is left
// out rather than the packet cut when a long company number leaves no room.
void formatProfilePacket(const Context& ctx, char* out, size_t cap);
// {"type":"cascade_params","part":k,"params":{"name":[value,min,max],...}}, as many parts as needed.
void sendCascadeParams(Context& ctx);
// CONFIG_GET: {"type":"float_profile","part":N,"fields":{...}} packets with the live values in the
// contract's order, then {"type":"float_profile_end","version":V,"fields":N,"hash":"8 hex",
// "source":"...","experiment":bool} (experiment: the live values are not the stored ones).
void sendFloatProfile(Context& ctx);

}  // namespace fs::espa
