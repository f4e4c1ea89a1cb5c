// Text that crosses a line-oriented link (ESPB's USB lines, ESPA's reply frames) or lands in a JSON
// string. One received byte must never become a line break or a quote at the station.
#pragma once

#include <cstddef>

namespace fs::protocol {

// The characters of a text parameter (company number, controller name), checked by ESPB's parser
// and again by ESPA (a frame need not come from ESPB).
inline constexpr const char* kTextCharsetText = "A-Z a-z 0-9 _ -";
bool isTextParamChar(char c);

// Control characters: bytes below 0x20 and DEL (0x7f).
bool isControlChar(char c);

// Replaces every control character of the NUL-terminated `text` by '?', in place, so it prints as
// exactly one line. Returns how many were replaced.
size_t replaceControlChars(char* text);

// Writes `in` as the inside of a JSON string (quote, backslash and control characters escaped),
// cut to fit cap-1 characters without splitting an escape. Returns the length written.
size_t jsonEscape(const char* in, char* out, size_t cap);

}  // namespace fs::protocol
