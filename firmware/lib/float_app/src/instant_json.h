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

}  // namespace fs::espa
