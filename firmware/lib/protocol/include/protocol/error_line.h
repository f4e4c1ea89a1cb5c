// Error lines: data with a grammar, the same from ESPB and from ESPA's console (contract 'errors').
//
//   line    := "ERR" SP result SP subject SP detail
//   result  := errResultName(ErrResult)       bad_line | bridge_busy | not_delivered | refused
//   subject := a command of the table | "STATUS" | kErrNoSubject ("-")
//   detail  := the sentence for a person: never parsed, never a control character
//
// ESPA's Error frames carry "<result> <subject> <detail>" (the line without "ERR "); ESPB checks that
// grammar before printing one, so a broken frame cannot name the wrong command to the station.
#pragma once

#include <cstddef>

#include "float_common.h"

namespace fs::protocol {

// "<result> <subject> <detail>" into `out` (cut to cap - 1; control characters printed as '?'); an
// empty or null subject is written as kErrNoSubject. Returns the length written.
size_t formatErrorText(ErrResult result, const char* subject, const char* detail, char* out, size_t cap);

// The same with "ERR " in front: the whole line.
size_t formatErrorLine(ErrResult result, const char* subject, const char* detail, char* out, size_t cap);

// True when `text` is "<result> <subject> <detail>" with a known result and subject; else `why`.
bool checkErrorText(const char* text, char* why, size_t cap);

}  // namespace fs::protocol
