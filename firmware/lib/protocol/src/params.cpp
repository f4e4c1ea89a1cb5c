// Parameter slots inside CommandFrame::payload. Values are copied with memcpy at the slot's byte
// offset: the frame is packed and the union's members overlap.
#include "protocol/params.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "protocol/safe_text.h"

namespace fs::protocol {
namespace {

constexpr size_t kPayloadBytes = sizeof(CommandFrame::payload);
// A text parameter fills one 16-byte slot (15 characters + NUL), so numbers can follow it in the
// same payload (CASCADE_SET name value: text in slot 0, the f32 at f[4]).
constexpr size_t kTextCap = 16;

template <typename T>
T load(const CommandFrame& frame, const ParamSpec& param) {
  T value{};
  const size_t offset = param.slot * sizeof(T);
  if (offset + sizeof(T) <= kPayloadBytes) {
    std::memcpy(&value, reinterpret_cast<const uint8_t*>(&frame.payload) + offset, sizeof(T));
  }
  return value;
}

template <typename T>
void store(CommandFrame& frame, const ParamSpec& param, T value) {
  const size_t offset = param.slot * sizeof(T);
  if (offset + sizeof(T) <= kPayloadBytes) {
    std::memcpy(reinterpret_cast<uint8_t*>(&frame.payload) + offset, &value, sizeof(T));
  }
}

}  // namespace

const char* kindName(ParamKind kind) {
  switch (kind) {
    case ParamKind::F32:
      return "f32";
    case ParamKind::I32:
      return "i32";
    case ParamKind::U16:
      return "u16";
    case ParamKind::U64:
      return "u64";
    case ParamKind::Text:
      return "text";
  }
  return "?";
}

double paramValue(const CommandFrame& frame, const ParamSpec& param) {
  switch (param.kind) {
    case ParamKind::F32:
      return load<float>(frame, param);
    case ParamKind::I32:
      return load<int32_t>(frame, param);
    case ParamKind::U16:
      return load<uint16_t>(frame, param);
    case ParamKind::U64:
      return static_cast<double>(load<uint64_t>(frame, param));
    case ParamKind::Text: {
      const char* text = frame.payload.text + param.slot * kTextCap;
      size_t n = 0;
      while (n < kTextCap && text[n] != '\0') ++n;
      return static_cast<double>(n);
    }
  }
  return 0.0;
}

void paramText(const CommandFrame& frame, const ParamSpec& param, char* out, size_t cap) {
  if (cap == 0) return;
  out[0] = '\0';
  if (param.kind != ParamKind::Text) return;
  size_t n = 0;
  const char* text = frame.payload.text + param.slot * kTextCap;
  while (n + 1 < cap && n < kTextCap && text[n] != '\0') {
    out[n] = text[n];
    ++n;
  }
  out[n] = '\0';
}

void setParam(CommandFrame& frame, const ParamSpec& param, double value) {
  switch (param.kind) {
    case ParamKind::F32:
      store<float>(frame, param, static_cast<float>(value));
      break;
    case ParamKind::I32:
      store<int32_t>(frame, param, static_cast<int32_t>(value));
      break;
    case ParamKind::U16:
      store<uint16_t>(frame, param, static_cast<uint16_t>(value));
      break;
    case ParamKind::U64:
      store<uint64_t>(frame, param, static_cast<uint64_t>(value));
      break;
    case ParamKind::Text:
      break;
  }
}

void setTextParam(CommandFrame& frame, const ParamSpec& param, const char* text, size_t len) {
  if (param.kind != ParamKind::Text) return;
  char* slot = frame.payload.text + param.slot * kTextCap;
  std::memset(slot, 0, kTextCap);
  if (len > kTextCap - 1) len = kTextCap - 1;
  std::memcpy(slot, text, len);
}

void formatNumber(double value, char* out, size_t cap) {
  if (std::isfinite(value) && std::floor(value) == value && std::fabs(value) < 1e17) {
    std::snprintf(out, cap, "%.0f", value);  // integers in full, never 1e+02
    return;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(out, cap, "%.*g", precision, value);
    if (std::strtod(out, nullptr) == value) return;
  }
}

void formatFloat(float value, char* out, size_t cap) {
  if (std::isfinite(value) && std::floor(value) == value && std::fabs(value) < 1e17f) {
    std::snprintf(out, cap, "%.0f", static_cast<double>(value));
    return;
  }
  for (int precision = 1; precision <= 9; ++precision) {
    std::snprintf(out, cap, "%.*g", precision, static_cast<double>(value));
    if (std::strtof(out, nullptr) == value) return;
  }
}

namespace {

// ESPB's parser only sends A-Z a-z 0-9 _ -, but a frame need not come from ESPB: anything else would
// be persisted, then echoed into log lines and JSON. The offending byte is named, never echoed.
bool checkTextChars(const CommandFrame& frame, const ParamSpec& param, char* err, size_t cap) {
  const char* text = frame.payload.text;
  for (size_t i = 0; i < kTextCap && text[i] != '\0'; ++i) {
    if (isTextParamChar(text[i])) continue;
    char lo[32], hi[32];
    formatNumber(param.min, lo, sizeof lo);
    formatNumber(param.max, hi, sizeof hi);
    std::snprintf(err, cap, "%s: byte 0x%02X at position %zu is not allowed (valid: %s..%s characters of %s)",
                  param.name, static_cast<unsigned>(static_cast<unsigned char>(text[i])), i + 1, lo, hi,
                  kTextCharsetText);
    return false;
  }
  return true;
}

}  // namespace

bool checkParamRanges(const CommandFrame& frame, const CommandSpec& spec, char* err, size_t cap) {
  for (uint8_t i = 0; i < spec.param_count; ++i) {
    const ParamSpec& param = spec.params[i];
    const double value = paramValue(frame, param);
    // f32 travels as float: compare against the bounds as floats too, so "1.0" is not "above 1".
    const bool is_float = param.kind == ParamKind::F32;
    const double lo = is_float ? static_cast<double>(static_cast<float>(param.min)) : param.min;
    const double hi = is_float ? static_cast<double>(static_cast<float>(param.max)) : param.max;
    if (param.kind == ParamKind::Text && !checkTextChars(frame, param, err, cap)) return false;
    if (std::isfinite(value) && value >= lo && value <= hi) continue;
    char v[32], a[32], b[32];
    if (is_float) {
      formatFloat(static_cast<float>(value), v, sizeof v);
    } else {
      formatNumber(value, v, sizeof v);
    }
    formatNumber(param.min, a, sizeof a);
    formatNumber(param.max, b, sizeof b);
    if (param.kind == ParamKind::Text) {
      std::snprintf(err, cap, "%s has %s characters, valid %s..%s", param.name, v, a, b);
    } else {
      std::snprintf(err, cap, "%s=%s outside [%s, %s]", param.name, v, a, b);
    }
    return false;
  }
  return true;
}

}  // namespace fs::protocol
