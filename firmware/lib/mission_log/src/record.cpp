#include "mission_log/record.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>

namespace fs::mission_log {
namespace {

constexpr int kFieldCount = 17;
constexpr int kNoCurrentFieldCount = 16;  // before the current_ma column
constexpr int kLegacyFieldCount = 15;     // before the hil column

bool phaseChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == ':' || c == '.' || c == '=' ||
         c == '+' || c == '-';
}

bool companyChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}

double finite(float v) {
  return std::isfinite(v) ? static_cast<double>(v) : 0.0;
}

// What a column can hold (record.h): wide margins around anything the float measures, tight
// enough that every row fits kMaxRowLen and every replay packet fits a frame.
struct Limit {
  double lo, hi;
};
constexpr Limit kTimeLimit{0.0, kMaxTimeS};
constexpr Limit kPressureLimit{kMinPressureKpa, kMaxPressureKpa};
constexpr Limit kDepthLimit{-kMaxAbsDepthM, kMaxAbsDepthM};
constexpr Limit kSyringeLimit{-kMaxAbsSyringeU, kMaxAbsSyringeU};
constexpr Limit kCurrentLimit{-kMaxAbsCurrentMa, kMaxAbsCurrentMa};

// The value as written: finite (NaN is stored as 0) and clamped to its column, so the reader
// never rejects a row the writer produced.
double stored(float v, Limit limit) {
  const double d = finite(v);
  return d < limit.lo ? limit.lo : (d > limit.hi ? limit.hi : d);
}

// A value outside its column (1e39 would be read as infinity, 3.9e37 s fits no packet) can only
// come from damage: the row is rejected, and counted as unreadable by the replay.
bool parseFloat(const char* s, Limit limit, float& out) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || !std::isfinite(v) || v < limit.lo || v > limit.hi) return false;
  out = static_cast<float>(v);
  return true;
}

bool parseUnsigned(const char* s, uint64_t max, uint64_t& out) {
  if (*s < '0' || *s > '9') return false;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s, &end, 10);
  if (*end != '\0' || v > max) return false;
  out = v;
  return true;
}

}  // namespace

const char* kindName(RecordKind kind) {
  return record::name(kind);
}

void setPhase(Record& r, const char* text) {
  size_t i = 0;
  for (; text != nullptr && text[i] != '\0' && i + 1 < sizeof r.phase; ++i) {
    r.phase[i] = phaseChar(text[i]) ? text[i] : '_';
  }
  r.phase[i] = '\0';
}

void setCompany(Record& r, const char* text) {
  size_t i = 0;
  for (; text != nullptr && text[i] != '\0' && i + 1 < sizeof r.company; ++i) {
    r.company[i] = companyChar(text[i]) ? text[i] : '_';
  }
  r.company[i] = '\0';
}

uint16_t crc16(const char* data, size_t len) {
  uint16_t crc = 0xFFFF;
  for (size_t i = 0; i < len; ++i) {
    crc ^= static_cast<uint16_t>(static_cast<uint8_t>(data[i]) << 8);
    for (int b = 0; b < 8; ++b)
      crc = (crc & 0x8000) ? static_cast<uint16_t>((crc << 1) ^ 0x1021) : (crc << 1);
  }
  return crc;
}

size_t formatCsvRow(const Record& r, char* buf, size_t cap) {
  const int n = std::snprintf(
      buf, cap, "%s,%u,%.2f,%.2f,%.2f,%s,%.2f,%lu,%.4f,%u,%s,%.2f,%.2f,%llu,%d,%.0f,", r.company,
      static_cast<unsigned>(r.profile_id), stored(r.time_s, kTimeLimit),
      stored(r.pressure_kpa, kPressureLimit), stored(r.depth_m, kDepthLimit), r.phase,
      stored(r.sensor_depth_m, kDepthLimit), static_cast<unsigned long>(r.seq),
      stored(r.syringe_u, kSyringeLimit), static_cast<unsigned>(r.mission), kindName(r.kind),
      stored(r.depth_top_m, kDepthLimit), stored(r.depth_bottom_m, kDepthLimit),
      static_cast<unsigned long long>(r.utc_ms), r.hil ? 1 : 0, stored(r.current_ma, kCurrentLimit));
  if (n <= 0 || static_cast<size_t>(n) + 7 > cap) return 0;
  const uint16_t crc = crc16(buf, static_cast<size_t>(n));
  const int m = std::snprintf(buf + n, cap - static_cast<size_t>(n), "%04X\r\n", static_cast<unsigned>(crc));
  return static_cast<size_t>(n + m);
}

bool parseCsvRow(const char* line, size_t len, Record& out) {
  while (len > 0 && (line[len - 1] == '\r' || line[len - 1] == '\n')) --len;
  if (len == 0 || len >= kMaxRowLen) return false;
  // A NUL (flash garbage in a torn row) would end the row early: its CRC field could then read as
  // the valid "1A2B" before it, and a row the scan skipped would be replayed once sealed (fuzzer).
  if (std::memchr(line, '\0', len) != nullptr) return false;
  char row[kMaxRowLen];
  std::memcpy(row, line, len);
  row[len] = '\0';

  char* fields[kFieldCount];
  int count = 0;
  char* p = row;
  fields[count++] = p;
  for (; *p != '\0'; ++p) {
    if (*p != ',') continue;
    if (count >= kFieldCount) return false;
    *p = '\0';
    fields[count++] = p + 1;
  }
  if (count != kFieldCount && count != kNoCurrentFieldCount && count != kLegacyFieldCount) return false;
  // CRC over the original text up to and including the comma before the crc field.
  const size_t crc_offset = static_cast<size_t>(fields[count - 1] - row);
  if (std::strlen(fields[count - 1]) != 4) return false;
  char* end = nullptr;
  const unsigned long crc = std::strtoul(fields[count - 1], &end, 16);
  if (*end != '\0' || crc != crc16(line, crc_offset)) return false;

  Record r;
  uint64_t u = 0;
  setCompany(r, fields[0]);
  if (!parseUnsigned(fields[1], 65535, u)) return false;
  r.profile_id = static_cast<uint16_t>(u);
  if (!parseFloat(fields[2], kTimeLimit, r.time_s) ||
      !parseFloat(fields[3], kPressureLimit, r.pressure_kpa) ||
      !parseFloat(fields[4], kDepthLimit, r.depth_m))
    return false;
  setPhase(r, fields[5]);
  if (!parseFloat(fields[6], kDepthLimit, r.sensor_depth_m)) return false;
  if (!parseUnsigned(fields[7], 0xFFFFFFFFu, u)) return false;
  r.seq = static_cast<uint32_t>(u);
  if (!parseFloat(fields[8], kSyringeLimit, r.syringe_u)) return false;
  if (!parseUnsigned(fields[9], 65535, u)) return false;
  r.mission = static_cast<uint16_t>(u);
  bool kind_ok = false;
  for (RecordKind k : record::kAll) {
    if (std::strcmp(fields[10], kindName(k)) == 0) {
      r.kind = k;
      kind_ok = true;
    }
  }
  if (!kind_ok) return false;
  if (!parseFloat(fields[11], kDepthLimit, r.depth_top_m) ||
      !parseFloat(fields[12], kDepthLimit, r.depth_bottom_m))
    return false;
  if (!parseUnsigned(fields[13], UINT64_MAX, u)) return false;
  r.utc_ms = u;
  if (count >= kNoCurrentFieldCount) {
    if (std::strcmp(fields[14], "0") != 0 && std::strcmp(fields[14], "1") != 0) return false;
    r.hil = fields[14][0] == '1';
  }
  if (count == kFieldCount && !parseFloat(fields[15], kCurrentLimit, r.current_ma)) return false;
  out = r;
  return true;
}

namespace {

int formatJsonWith(const Record& r, const char* phase, bool with_utc, bool with_ref, bool with_diag,
                   char* buf, size_t cap) {
  char utc[32] = "";
  if (with_utc && r.utc_ms != 0) {
    std::snprintf(utc, sizeof utc, ",\"utc_ms\":%llu", static_cast<unsigned long long>(r.utc_ms));
  }
  char ref[20] = "";
  if (with_ref) {
    std::snprintf(ref, sizeof ref, ",\"ref\":\"%s\"", r.depth_m == r.depth_bottom_m ? "bottom" : "top");
  }
  char diag[64] = "";
  if (with_diag) {
    std::snprintf(diag, sizeof diag, ",\"sensor_depth_m\":%.2f,\"syringe_u\":%.4f", finite(r.sensor_depth_m),
                  finite(r.syringe_u));
  }
  return std::snprintf(
      buf, cap,
      "{\"company_number\":\"%s\",\"profile_id\":%u,\"time_s\":%.2f,\"pressure_kpa\":%.2f,"
      "\"depth_m\":%.2f,\"phase\":\"%s\"%s,\"seq\":%lu,\"kind\":\"%s\"%s,\"depth_top_m\":%.2f,"
      "\"depth_bottom_m\":%.2f%s%s}",
      r.company, static_cast<unsigned>(r.profile_id), finite(r.time_s), finite(r.pressure_kpa),
      finite(r.depth_m), phase, diag, static_cast<unsigned long>(r.seq), kindName(r.kind), ref,
      finite(r.depth_top_m), finite(r.depth_bottom_m), utc, r.hil ? ",\"hil\":1" : "");
}

}  // namespace

size_t formatJson(const Record& r, char* buf, size_t cap) {
  // Fallbacks, least useful first: utc_ms (the pre-descent packet has it), ref (derivable from the
  // explicit top/bottom depths), then the phase's tail; last, for values near their column limits,
  // the diagnostics (sensor_depth_m, syringe_u) with the phase's tail again.
  int n = formatJsonWith(r, r.phase, true, true, true, buf, cap);
  if (n >= 0 && static_cast<size_t>(n) < cap) return static_cast<size_t>(n);
  n = formatJsonWith(r, r.phase, false, true, true, buf, cap);
  if (n >= 0 && static_cast<size_t>(n) < cap) return static_cast<size_t>(n);
  for (const bool with_diag : {true, false}) {
    char phase[sizeof r.phase];
    std::snprintf(phase, sizeof phase, "%s", r.phase);
    for (size_t len = std::strlen(phase);; --len) {
      phase[len] = '\0';
      n = formatJsonWith(r, phase, false, false, with_diag, buf, cap);
      if (n >= 0 && static_cast<size_t>(n) < cap) return static_cast<size_t>(n);
      if (len == 0) break;
    }
  }
  if (cap > 0) buf[0] = '\0';
  return 0;
}

}  // namespace fs::mission_log
