#include "console_commands.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "config.h"
#include "protocol/error_line.h"

namespace fs::espa {
namespace {

const ConsoleCommand kCommands[] = {
    {"SIM_ON", "SIM_ON"},
    {"SIM_OFF", "SIM_OFF"},
    {"SIM_GET", "SIM_GET"},
    {"SIM_CONFIG", "SIM_CONFIG <uNeutral> <accelGain> <dragQuad> <poolDepth> | SIM_CONFIG key=value ..."},
    {"DUMP_LOG", "DUMP_LOG"},
};

}  // namespace

const ConsoleCommand* consoleCommands(size_t& count) {
  count = sizeof kCommands / sizeof kCommands[0];
  return kCommands;
}

void ConsoleCommands::error(ErrResult result, const char* subject, const char* fmt, ...) {
  char text[320];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(text, sizeof text, fmt, args);
  va_end(args);
  char line[sizeof text + 40];
  protocol::formatErrorLine(result, subject, text, line, sizeof line);
  ctx_.consoleLine(line);
}

bool ConsoleCommands::handle(const char* line, size_t len, uint32_t now_ms, const char* busy) {
  while (len > 0 && (*line == ' ' || *line == '\t')) {
    ++line;
    --len;
  }
  size_t word = 0;
  while (word < len && line[word] != ' ' && line[word] != '\t') ++word;
  const ConsoleCommand* cmd = nullptr;
  for (const ConsoleCommand& c : kCommands)
    if (std::strlen(c.name) == word && std::strncmp(c.name, line, word) == 0) cmd = &c;
  if (cmd == nullptr) return false;
  char args[128];
  const size_t alen = len - word;
  if (alen >= sizeof args) {
    error(ErrResult::BadLine, cmd->name, "line too long");
    return true;
  }
  std::memcpy(args, line + word, alen);
  args[alen] = '\0';
  bool blank = true;
  for (size_t i = 0; i < alen; ++i) blank = blank && (args[i] == ' ' || args[i] == '\t' || args[i] == '\r');
  if (std::strcmp(cmd->name, "SIM_CONFIG") != 0 && !blank) {
    error(ErrResult::BadLine, cmd->name, "takes no parameters (usage: %s)", cmd->usage);
    return true;
  }
  if (std::strcmp(cmd->name, "SIM_ON") == 0) {
    simOn(now_ms, busy);
  } else if (std::strcmp(cmd->name, "SIM_OFF") == 0) {
    simOff(busy);
  } else if (std::strcmp(cmd->name, "SIM_GET") == 0) {
    simGet();
  } else if (std::strcmp(cmd->name, "SIM_CONFIG") == 0) {
    simConfig(args, busy);
  } else if (busy != nullptr) {
    error(ErrResult::Refused, "DUMP_LOG", "ESPA is busy (%s); try again when it is idle", busy);
  } else if (dump_.active()) {
    error(ErrResult::Refused, "DUMP_LOG", "a dump is already running");
  } else {
    ctx_.consoleLine("# DUMP_LOG: the flash log as CSV follows (the station's export columns)");
    dump_.start(now_ms);
  }
  return true;
}

void ConsoleCommands::tick(uint32_t now_ms) {
  dump_.tick(now_ms);
  if (!ctx_.hil.active() || !ctx_.hil_pressure.realValid()) return;
  const float excess = ctx_.hil_pressure.realMbar() - ctx_.depth.zeroMbar();
  if (excess < kWetMbar || (warned_wet_ && now_ms - wet_warn_ms_ < kWetWarnMs)) return;
  warned_wet_ = true;
  wet_warn_ms_ = now_ms;
  ctx_.event(
      "HIL WARNING: the real Bar02 reads %.0f mbar above the surface zero (~%.1f m of water) but the depth "
      "in use is SIMULATED: STOP, then SIM_OFF",
      static_cast<double>(excess),
      static_cast<double>(excess) * 100.0 / (config::WATER_DENSITY_FRESH * config::GRAVITY));
}

void ConsoleCommands::simOn(uint32_t now_ms, const char* busy) {
  if (ctx_.hil.active()) {
    ctx_.consoleLine("# SIM_ON: HIL is already on (depth SIMULATED)");
    return;
  }
  if (busy != nullptr) {
    error(ErrResult::Refused, "SIM_ON", "ESPA is busy (%s); HIL starts only when idle, no mission running",
          busy);
    return;
  }
  if (ctx_.depth.zeroFromDefault()) {
    error(ErrResult::Refused, "SIM_ON",
          "no surface zero was measured at boot (Bar02 missing?); HIL needs the real Bar02");
    return;
  }
  if (!ctx_.hil_pressure.realValid()) {
    error(ErrResult::Refused, "SIM_ON",
          "the real Bar02 gives no valid reading; HIL needs it at surface pressure");
    return;
  }
  const float excess = ctx_.hil_pressure.realMbar() - ctx_.depth.zeroMbar();
  if (std::fabs(excess) > kSurfaceMbar) {
    error(ErrResult::Refused, "SIM_ON",
          "the real Bar02 reads %.1f mbar, %+.1f mbar from the surface zero %.1f (limit %.0f): "
          "HIL runs only with the float dry at surface pressure",
          static_cast<double>(ctx_.hil_pressure.realMbar()), static_cast<double>(excess),
          static_cast<double>(ctx_.depth.zeroMbar()), static_cast<double>(kSurfaceMbar));
    return;
  }
  ctx_.hil.start(now_ms, ctx_.depth.zeroMbar());
  ctx_.log.setHil(true);
  ctx_.event("HIL on: depth is SIMULATED (float-sim's pool, piston from the stepper); log rows marked hil");
  simGet();
}

void ConsoleCommands::simOff(const char* busy) {
  if (!ctx_.hil.active()) {
    ctx_.consoleLine("# SIM_OFF: HIL is already off (depth from the Bar02)");
    return;
  }
  if (busy != nullptr) {
    error(ErrResult::Refused, "SIM_OFF", "ESPA is busy (%s); STOP it first or wait for it to end", busy);
    return;
  }
  ctx_.hil.stop();
  ctx_.log.setHil(false);
  ctx_.event("HIL off: depth from the Bar02 again");
}

void ConsoleCommands::simGet() {
  const HilConfig& c = ctx_.hil.config();
  char line[360];
  int n = std::snprintf(line, sizeof line, "# SIM %s |", ctx_.hil.active() ? "on (depth SIMULATED)" : "off");
  size_t count = 0;
  const HilKey* keys = hilKeys(count);
  for (size_t i = 0; i < count && n > 0 && static_cast<size_t>(n) < sizeof line; ++i)
    n += std::snprintf(line + n, sizeof line - static_cast<size_t>(n), " %s=%g", keys[i].name,
                       static_cast<double>(c.*(keys[i].field)));
  if (n > 0 && static_cast<size_t>(n) < sizeof line)
    std::snprintf(line + n, sizeof line - static_cast<size_t>(n),
                  " | reference: uNeutral=%.3f accelGain=%.4f dragQuad=%.3f poolDepth=%.2f",
                  static_cast<double>(c.neutral_u), ctx_.hil.accelGain(), ctx_.hil.dragQuad(),
                  static_cast<double>(c.pool_depth_m));
  ctx_.consoleLine(line);
  std::snprintf(
      line, sizeof line,
      "# SIM pool: top %.3f m, velocity %+.3f m/s, u %.3f, pressure %.2f mbar, antenna %+.3f m%s, %s, "
      "lag %lu ms",
      ctx_.hil.topDepthM(), ctx_.hil.velocityMS(), HilPool::uFromPosition(ctx_.hw.stepper.position()),
      ctx_.hil.pressureMbar(), ctx_.hil.antennaClearanceM(),
      ctx_.hil.radioBlocked() ? " (radio held off)" : "",
      ctx_.hil.plant().held() ? "held at the surface until a mission or move" : "free",
      static_cast<unsigned long>(ctx_.hil.lagMs()));
  ctx_.consoleLine(line);
}

void ConsoleCommands::simConfig(const char* args, const char* busy) {
  if (busy != nullptr) {
    error(ErrResult::Refused, "SIM_CONFIG", "ESPA is busy (%s); the pool changes only while idle", busy);
    return;
  }
  HilConfig next;
  char err[600];
  if (!ctx_.hil.parseConfig(args, next, err, sizeof err)) {
    error(ErrResult::BadLine, "SIM_CONFIG", "%s", err);
    return;
  }
  ctx_.hil.configure(next);
  ctx_.consoleLine("# SIM_CONFIG applied (RAM only; the pool restarts at the surface)");
  simGet();
}

}  // namespace fs::espa
