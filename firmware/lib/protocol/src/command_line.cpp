// ESPB's USB line parser (grammar in command_line.h). Every rejection names what was wrong and
// what is valid, so the station can show it instead of timing out.
#include "protocol/command_line.h"

#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "protocol/params.h"
#include "protocol/safe_text.h"

namespace fs::protocol {
namespace {

struct Token {
  const char* p;
  size_t n;
};

constexpr int kMaxTokens = kMaxParams + 2;  // name + params + one extra to detect "too many"

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

int tokenize(const char* s, size_t len, Token* out, int cap) {
  int count = 0;
  size_t i = 0;
  while (i < len) {
    while (i < len && isSpace(s[i])) ++i;
    if (i >= len) break;
    const size_t start = i;
    while (i < len && !isSpace(s[i])) ++i;
    if (count < cap) out[count] = Token{s + start, i - start};
    ++count;
  }
  return count;
}

// Appends printf-formatted text at the end of `buf`.
void append(char* buf, size_t cap, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
void append(char* buf, size_t cap, const char* fmt, ...) {
  const size_t used = std::strlen(buf);
  if (used + 1 >= cap) return;
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf + used, cap - used, fmt, args);
  va_end(args);
}

void describeParam(const ParamSpec& param, char* buf, size_t cap) {
  char lo[32], hi[32];
  formatNumber(param.min, lo, sizeof lo);
  formatNumber(param.max, hi, sizeof hi);
  if (param.kind == ParamKind::Text) {
    append(buf, cap, "%s (text %s..%s chars)", param.name, lo, hi);
  } else {
    append(buf, cap, "%s (%s %s..%s)", param.name, kindName(param.kind), lo, hi);
  }
}

// Type range of an integer kind (ESPB checks only these; the table ranges are ESPA's).
void typeRange(ParamKind kind, double& lo, double& hi) {
  switch (kind) {
    case ParamKind::U16:
      lo = 0;
      hi = 65535;
      return;
    case ParamKind::I32:
      lo = -2147483648.0;
      hi = 2147483647.0;
      return;
    default:
      lo = 0;
      hi = 18446744073709551615.0;
      return;
  }
}

// strchr also finds the terminator, so NUL is excluded explicitly.
bool allOf(const Token& t, const char* allowed) {
  for (size_t i = 0; i < t.n; ++i) {
    if (t.p[i] == '\0' || std::strchr(allowed, t.p[i]) == nullptr) return false;
  }
  return t.n > 0;
}

bool allTextChars(const Token& t) {
  for (size_t i = 0; i < t.n; ++i) {
    if (!isTextParamChar(t.p[i])) return false;
  }
  return t.n > 0;
}

// Separators and line endings are the only control characters a line may hold: anything else
// (NUL from a USB plug/unplug, ESC, DEL...) would pass into a token or an echoed error.
bool findControlChar(const char* line, size_t len, size_t& at) {
  for (size_t i = 0; i < len; ++i) {
    const char c = line[i];
    if (c == '\t' || c == '\r' || c == '\n') continue;
    if (isControlChar(c)) {
      at = i;
      return true;
    }
  }
  return false;
}

// Parses one parameter token into the frame; on failure writes the reason into `err`.
bool parseParam(const ParamSpec& param, const Token& t, CommandFrame& frame, char* err, size_t cap) {
  char tok[kMaxLineLen + 1];
  const size_t n = t.n < kMaxLineLen ? t.n : kMaxLineLen;
  std::memcpy(tok, t.p, n);
  tok[n] = '\0';

  if (param.kind == ParamKind::Text) {
    const bool charset_ok = allTextChars(t);
    if (!charset_ok || static_cast<double>(t.n) < param.min || static_cast<double>(t.n) > param.max) {
      char lo[32], hi[32];
      formatNumber(param.min, lo, sizeof lo);
      formatNumber(param.max, hi, sizeof hi);
      std::snprintf(err, cap, "%s: \"%s\" must be %s..%s characters of %s", param.name, tok, lo, hi,
                    kTextCharsetText);
      return false;
    }
    setTextParam(frame, param, t.p, t.n);
    return true;
  }

  if (param.kind == ParamKind::F32) {
    char* end = nullptr;
    errno = 0;
    const double v = allOf(t, "0123456789+-.eE") ? std::strtod(tok, &end) : NAN;
    const bool ok =
        end != nullptr && *end == '\0' && std::isfinite(v) && std::fabs(v) <= 3.4028234663852886e38;
    if (!ok) {
      std::snprintf(err, cap, "%s: \"%s\" is not a finite number (f32)", param.name, tok);
      return false;
    }
    setParam(frame, param, v);
    return true;
  }

  double lo = 0, hi = 0;
  typeRange(param.kind, lo, hi);
  const bool is_signed = param.kind == ParamKind::I32;
  bool ok = allOf(t, is_signed ? "0123456789+-" : "0123456789+");
  double value = 0;
  if (ok) {
    char* end = nullptr;
    errno = 0;
    if (param.kind == ParamKind::U64) {
      const unsigned long long v = std::strtoull(tok, &end, 10);
      ok = end != tok && *end == '\0' && errno == 0;
      if (ok) {
        // Stored exactly: a double cannot hold every u64.
        const uint64_t exact = v;
        std::memcpy(reinterpret_cast<uint8_t*>(&frame.payload) + param.slot * sizeof exact, &exact,
                    sizeof exact);
        return true;
      }
    } else {
      const long long v = std::strtoll(tok, &end, 10);
      ok = end != tok && *end == '\0' && errno == 0;
      value = static_cast<double>(v);
      ok = ok && value >= lo && value <= hi;
    }
  }
  if (!ok) {
    char a[32], b[32];
    formatNumber(lo, a, sizeof a);
    formatNumber(hi, b, sizeof b);
    std::snprintf(err, cap, "%s: \"%s\" is not a %s (%s..%s)", param.name, tok, kindName(param.kind), a, b);
    return false;
  }
  setParam(frame, param, value);
  return true;
}

ParsedLine error(ParsedLine& r) {
  r.kind = LineKind::Error;
  r.spec = nullptr;
  return r;
}

}  // namespace

ParsedLine parseCommandLine(const char* line, size_t len) {
  ParsedLine r;
  if (len > kMaxLineLen) {
    std::snprintf(r.error, sizeof r.error, "line too long (%zu characters, max %zu)", len, kMaxLineLen);
    return error(r);
  }
  size_t bad = 0;
  if (findControlChar(line, len, bad)) {
    std::snprintf(
        r.error, sizeof r.error,
        "control character 0x%02X at column %zu (valid: printable characters, tokens separated by spaces "
        "or tabs)",
        static_cast<unsigned>(static_cast<unsigned char>(line[bad])), bad + 1);
    return error(r);
  }
  Token tokens[kMaxTokens];
  const int count = tokenize(line, len, tokens, kMaxTokens);
  if (count == 0) return r;  // empty line: ignored

  const Token& name = tokens[0];
  const int given = count - 1;
  if (name.n == std::strlen(kStatusCommand) && std::memcmp(name.p, kStatusCommand, name.n) == 0) {
    if (given != 0) {
      r.subject = kStatusCommand;
      std::snprintf(r.error, sizeof r.error, "takes no parameters");
      return error(r);
    }
    r.kind = LineKind::Status;
    return r;
  }

  const CommandSpec* spec = findCommand(name.p, name.n);
  if (spec == nullptr) {
    const int shown = name.n > 32 ? 32 : static_cast<int>(name.n);
    std::snprintf(r.error, sizeof r.error, "unknown command \"%.*s%s\" (valid: ", shown, name.p,
                  name.n > 32 ? "..." : "");
    for (const CommandSpec& c : kCommands) append(r.error, sizeof r.error, "%s, ", c.name);
    append(r.error, sizeof r.error, "%s)", kStatusCommand);
    return error(r);
  }

  r.subject = spec->name;  // every error from here on is about this command
  if (given != spec->param_count) {
    if (spec->param_count == 0) {
      std::snprintf(r.error, sizeof r.error, "takes no parameters");
    } else {
      std::snprintf(r.error, sizeof r.error,
                    "needs %u parameter%s: ", static_cast<unsigned>(spec->param_count),
                    spec->param_count == 1 ? "" : "s");
      for (uint8_t i = 0; i < spec->param_count; ++i) {
        if (i > 0) append(r.error, sizeof r.error, " ");
        describeParam(spec->params[i], r.error, sizeof r.error);
      }
    }
    return error(r);
  }

  CommandFrame frame{};
  frame.version = kProtocolVersion;
  frame.command = static_cast<uint8_t>(spec->number);
  frame.seq = 0;
  for (uint8_t i = 0; i < spec->param_count; ++i) {
    if (!parseParam(spec->params[i], tokens[i + 1], frame, r.error, sizeof r.error)) return error(r);
  }
  r.kind = LineKind::Command;
  r.subject = nullptr;
  r.spec = spec;
  r.frame = frame;
  return r;
}

}  // namespace fs::protocol
