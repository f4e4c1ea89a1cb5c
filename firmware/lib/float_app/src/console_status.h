// ESPA's answer to STATUS typed on its own console: the cycle state, the command in hand, homing,
// the emergency-stop latch, the syringe, the depth, the log and HIL, on one "# ESPA ..." line.
#pragma once

#include <cstddef>

#include "context.h"
#include "float_common.h"

namespace fs::espa {

// `state`: the command cycle's state text; `active`: the command in hand (nullptr: none).
void formatConsoleStatus(const Context& ctx, const char* state, const CommandSpec* active, char* out,
                         size_t cap);

}  // namespace fs::espa
