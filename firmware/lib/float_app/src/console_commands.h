// ESPA's console-only bench commands (USB serial, never on the radio; reference v11): the HIL mode
// and DUMP_LOG. Lines whose first word is one of kConsoleCommands are handled here, everything else
// goes to the command table's parser.
//
//   SIM_ON       HIL on: depth from the simulated pool (refused unless idle with the real Bar02 at
//                surface pressure)
//   SIM_OFF      HIL off: depth from the Bar02 again (refused while a job runs)
//   SIM_GET      one line: state, parameters (ours and the reference's), pool state
//   SIM_CONFIG   <uNeutral> <accelGain> <dragQuad> <poolDepth> | key=value ...  (refused while a job runs)
//   DUMP_LOG     the flash log as CSV, the station's export columns (log_dump.h)
#pragma once

#include <cstddef>
#include <cstdint>

#include "context.h"
#include "log_dump.h"

namespace fs::espa {

struct ConsoleCommand {
  const char* name;
  const char* usage;
};
const ConsoleCommand* consoleCommands(size_t& count);

class ConsoleCommands {
 public:
  static constexpr float kSurfaceMbar = 10.0f;  // real Bar02 within this of the surface zero: "dry"

  explicit ConsoleCommands(Context& ctx) : ctx_(ctx), dump_(ctx.log, ctx.hw.console) {}
  // True when the line was one of ours (handled, answered on the console). `busy` names the job or
  // state that is running, nullptr when ESPA is idle.
  bool handle(const char* line, size_t len, uint32_t now_ms, const char* busy);
  // Paces DUMP_LOG; while HIL is on, warns (every kWetWarnMs) if the real Bar02 says the float is
  // actually in the water: its depth would then be a lie.
  void tick(uint32_t now_ms);
  static constexpr float kWetMbar = 50.0f;  // ~0.5 m of water above the surface zero
  static constexpr uint32_t kWetWarnMs = 10000;
  void stop() { dump_.abort(); }

 private:
  void simOn(uint32_t now_ms, const char* busy);
  void simOff(const char* busy);
  void simGet();
  void simConfig(const char* args, const char* busy);
  // "ERR <result> <subject> <detail>" (protocol/error_line.h) on ESPA's console.
  void error(ErrResult result, const char* subject, const char* fmt, ...)
      __attribute__((format(printf, 4, 5)));

  Context& ctx_;
  LogDump dump_;
  bool warned_wet_ = false;
  uint32_t wet_warn_ms_ = 0;
};

}  // namespace fs::espa
