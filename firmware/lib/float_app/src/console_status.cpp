#include "console_status.h"

#include <cstdio>

namespace fs::espa {

void formatConsoleStatus(const Context& ctx, const char* state, const CommandSpec* active, char* out,
                         size_t cap) {
  std::snprintf(out, cap, "# ESPA %s%s%s | homed %s | latched %s | u %.3f | bottom %.2f m | log %lu rows%s%s",
                state, active != nullptr ? " " : "", active != nullptr ? active->name : "",
                ctx.motion.homed() ? "yes" : "no", ctx.motion.latched() ? ctx.motion.latchReason() : "no",
                static_cast<double>(ctx.motion.uActual()), static_cast<double>(ctx.depth.latest().bottom_m),
                static_cast<unsigned long>(ctx.log.recordCount()), ctx.log.hasUnsentData() ? " unsent" : "",
                ctx.hil.active() ? " | HIL: depth SIMULATED" : "");
}

}  // namespace fs::espa
