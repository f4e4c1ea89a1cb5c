#include "fuzz_support.h"

#include <cstring>

namespace fs::fuzz {
namespace {

struct JsonCursor {
  const char* p;
  const char* end;
  int depth = 0;

  void ws() {
    while (p < end && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')) ++p;
  }
  bool eat(char c) {
    if (p < end && *p == c) {
      ++p;
      return true;
    }
    return false;
  }
  bool literal(const char* word) {
    const size_t n = std::strlen(word);
    if (static_cast<size_t>(end - p) < n || std::memcmp(p, word, n) != 0) return false;
    p += n;
    return true;
  }
  static bool digit(char c) { return c >= '0' && c <= '9'; }
  bool number() {
    eat('-');
    if (eat('0')) {
    } else if (p < end && digit(*p) && *p != '0') {
      while (p < end && digit(*p)) ++p;
    } else {
      return false;
    }
    if (eat('.')) {
      if (p >= end || !digit(*p)) return false;
      while (p < end && digit(*p)) ++p;
    }
    if (p < end && (*p == 'e' || *p == 'E')) {
      ++p;
      if (!eat('+')) eat('-');
      if (p >= end || !digit(*p)) return false;
      while (p < end && digit(*p)) ++p;
    }
    return true;
  }
  bool string() {
    if (!eat('"')) return false;
    while (p < end) {
      const unsigned char c = static_cast<unsigned char>(*p++);
      if (c == '"') return true;
      if (c < 0x20) return false;
      if (c == '\\') {
        if (p >= end) return false;
        const char e = *p++;
        if (e == 'u') {
          for (int i = 0; i < 4; ++i) {
            if (p >= end || std::strchr("0123456789abcdefABCDEF", *p) == nullptr) return false;
            ++p;
          }
        } else if (std::strchr("\"\\/bfnrt", e) == nullptr) {
          return false;
        }
      }
    }
    return false;
  }
  bool value() {
    ws();
    if (p >= end) return false;
    bool ok = false;
    switch (*p) {
      case '{':
        ok = object();
        break;
      case '[':
        ok = array();
        break;
      case '"':
        ok = string();
        break;
      case 't':
        ok = literal("true");
        break;
      case 'f':
        ok = literal("false");
        break;
      case 'n':
        ok = literal("null");
        break;
      default:
        ok = number();
    }
    ws();
    return ok;
  }
  bool array() {
    if (++depth > 16 || !eat('[')) return false;
    ws();
    if (!eat(']')) {
      do {
        if (!value()) return false;
      } while (eat(','));
      if (!eat(']')) return false;
    }
    --depth;
    return true;
  }
  bool object() {
    if (++depth > 16 || !eat('{')) return false;
    ws();
    if (!eat('}')) {
      do {
        ws();
        if (!string()) return false;
        ws();
        if (!eat(':') || !value()) return false;
      } while (eat(','));
      if (!eat('}')) return false;
    }
    --depth;
    return true;
  }
};

}  // namespace

bool tolerated(const char* defect) {
  const char* list = std::getenv("FS_FUZZ_TOLERATE");
  if (list == nullptr) return false;
  const size_t n = std::strlen(defect);
  for (const char* p = list; *p != '\0';) {
    const char* comma = std::strchr(p, ',');
    const size_t len = comma != nullptr ? static_cast<size_t>(comma - p) : std::strlen(p);
    if (len == n && std::memcmp(p, defect, n) == 0) return true;
    if (comma == nullptr) break;
    p = comma + 1;
  }
  return false;
}

bool isJsonObject(const char* text, size_t len) {
  JsonCursor c{text, text + len};
  c.ws();
  if (c.p >= c.end || *c.p != '{') return false;
  return c.value() && c.p == c.end;
}

bool isOneLine(const char* text, size_t len) {
  for (size_t i = 0; i < len; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 && c != '\t') return false;
    if (c == 0x7f) return false;
  }
  return true;
}

std::string canonicalLine(const CommandSpec& spec, const CommandFrame& frame) {
  std::string line = spec.name;
  for (uint8_t i = 0; i < spec.param_count; ++i) {
    const ParamSpec& param = spec.params[i];
    char tok[48] = {};
    switch (param.kind) {
      case ParamKind::F32:
        protocol::formatFloat(static_cast<float>(protocol::paramValue(frame, param)), tok, sizeof tok);
        break;
      case ParamKind::I32:
      case ParamKind::U16:
        protocol::formatNumber(protocol::paramValue(frame, param), tok, sizeof tok);
        break;
      case ParamKind::U64: {
        uint64_t v = 0;
        std::memcpy(&v, reinterpret_cast<const uint8_t*>(&frame.payload) + param.slot * sizeof v, sizeof v);
        std::snprintf(tok, sizeof tok, "%llu", static_cast<unsigned long long>(v));
        break;
      }
      case ParamKind::Text:
        protocol::paramText(frame, param, tok, sizeof tok);
        break;
    }
    line += ' ';
    line += tok;
  }
  return line;
}

}  // namespace fs::fuzz
