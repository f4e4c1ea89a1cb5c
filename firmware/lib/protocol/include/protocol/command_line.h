// ESPB's USB line parser: one text line -> one CommandFrame (or STATUS, or an explicit error).
// ESPB checks syntax and each number's type range only; ESPA checks the table's min..max ranges
// (params.h), so a rejected value is reported by the float that owns the rule.
#pragma once

#include <cstddef>
#include <cstdint>

#include "float_common.h"

namespace fs::protocol {

inline constexpr size_t kMaxLineLen = 95;  // longer lines are rejected (96-byte buffer with NUL)
// Room for "unknown command ..." with every command name of the table (31 names: 403 characters).
inline constexpr size_t kErrorLen = 512;

enum class LineKind : uint8_t { Empty, Status, Command, Error };

struct ParsedLine {
  LineKind kind = LineKind::Empty;
  const CommandSpec* spec = nullptr;  // Command only
  CommandFrame frame{};               // Command only: version, command and payload set, seq = 0
  char error[kErrorLen] = {};         // Error only: the detail (error_line.h), without the command
  const char* subject = nullptr;      // Error only: the command (or STATUS) it is about, if one
};

// Rules: trim surrounding whitespace; an empty line is ignored; tokens are separated by runs of
// spaces or tabs; the first token is the command name (exact, case-sensitive); the parameter count
// must match the table; every number must be consumed whole and be finite; u16/i32/u64 are
// integers within their type's range; text tokens are 1..15 of A-Z a-z 0-9 _ -; STATUS takes no
// tokens; a line longer than kMaxLineLen characters is rejected, and so is a line holding a control
// character other than tab, CR or LF (NUL, ESC, DEL...).
ParsedLine parseCommandLine(const char* line, size_t len);

// "STATUS" is ESPB's own command, answered locally from its cache.
inline constexpr const char* kStatusCommand = "STATUS";

}  // namespace fs::protocol
