#include "protocol/safe_text.h"

#include <cstdio>
#include <cstring>

namespace fs::protocol {

bool isTextParamChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}

bool isControlChar(char c) {
  const unsigned char u = static_cast<unsigned char>(c);
  return u < 0x20 || u == 0x7f;
}

size_t replaceControlChars(char* text) {
  size_t replaced = 0;
  for (char* p = text; *p != '\0'; ++p) {
    if (!isControlChar(*p)) continue;
    *p = '?';
    ++replaced;
  }
  return replaced;
}

size_t jsonEscape(const char* in, char* out, size_t cap) {
  if (cap == 0) return 0;
  size_t n = 0;
  for (const char* p = in; *p != '\0'; ++p) {
    char piece[8];
    const unsigned char c = static_cast<unsigned char>(*p);
    if (c == '"' || c == '\\') {
      piece[0] = '\\';
      piece[1] = *p;
      piece[2] = '\0';
    } else if (isControlChar(*p)) {
      std::snprintf(piece, sizeof piece, "\\u%04x", static_cast<unsigned>(c));
    } else {
      piece[0] = *p;
      piece[1] = '\0';
    }
    const size_t len = std::strlen(piece);
    if (n + len + 1 > cap) break;
    std::memcpy(out + n, piece, len);
    n += len;
  }
  out[n] = '\0';
  return n;
}

}  // namespace fs::protocol
