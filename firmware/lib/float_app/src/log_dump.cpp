#include "log_dump.h"

#include <cstdio>
#include <cstring>

#include "float_common.h"
#include "mission_log/record.h"

namespace fs::espa {
namespace {

constexpr size_t kSpecColumns = 7;  // export.py SPEC_COLUMNS: the flash header's first seven
// A replay packet plus the utc_ms the radio had no room for (formatJson leaves it out first).
constexpr size_t kDumpJsonLen = kReplyTextLen + 32;

// export.py mission_csv: a record the radio sent without its utc_ms gets it as its last key. The
// station derives it from the pre-descent packet (utc.py); here it is the flash row's own stamp.
void appendUtc(const mission_log::Record& r, char* json, size_t cap) {
  if (r.utc_ms == 0 || std::strstr(json, "\"utc_ms\"") != nullptr) return;
  const size_t len = std::strlen(json);
  if (len < 2 || json[len - 1] != '}') return;
  std::snprintf(json + len - 1, cap - (len - 1), ",\"utc_ms\":%llu}",
                static_cast<unsigned long long>(r.utc_ms));
}

// A flat JSON object's members, in order. Keys and values are pointers into `buf` (NUL-terminated
// in place); string values lose their quotes. The float's packets have no escapes or nesting.
struct Member {
  const char* key;
  const char* value;
  bool text;
};

size_t members(char* buf, Member* out, size_t cap) {
  char* p = buf;
  if (*p++ != '{') return 0;
  size_t n = 0;
  while (*p == '"' && n < cap) {
    char* key = ++p;
    p = std::strchr(p, '"');
    if (p == nullptr || p[1] != ':') return 0;
    *p = '\0';
    p += 2;
    const bool text = *p == '"';
    char* value = text ? ++p : p;
    p = text ? std::strchr(p, '"') : std::strpbrk(p, ",}");
    if (p == nullptr) return 0;
    if (text) *p++ = '\0';
    const char sep = *p;
    *p = '\0';
    out[n++] = Member{key, value, text};
    if (sep == '}') return n;
    if (sep != ',') return 0;
    ++p;
  }
  return 0;
}

// export.py _NUMBER: [+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?, whole text.
bool isNumber(const char* s) {
  if (*s == '+' || *s == '-') ++s;
  const char* digits = s;
  while (*s >= '0' && *s <= '9') ++s;
  const bool int_part = s != digits;
  if (*s == '.') {
    ++s;
    const char* frac = s;
    while (*s >= '0' && *s <= '9') ++s;
    if (!int_part && s == frac) return false;
  } else if (!int_part) {
    return false;
  }
  if (*s == 'e' || *s == 'E') {
    ++s;
    if (*s == '+' || *s == '-') ++s;
    const char* exp = s;
    while (*s >= '0' && *s <= '9') ++s;
    if (s == exp) return false;
  }
  return *s == '\0';
}

// export.py _safe_cell: text a spreadsheet would run as a formula gets a leading quote.
bool formulaStart(const char* s) {
  return *s == '=' || *s == '+' || *s == '-' || *s == '@' || *s == '\t' || *s == '\r';
}

}  // namespace

void LogDump::writeLine(const char* text) {
  console_.write(text, std::strlen(text));
  console_.write("\r\n", 2);
}

void LogDump::start(uint32_t now_ms) {
  reader_.rewind();
  column_count_ = 0;
  rows_ = 0;
  last_row_ms_ = now_ms;
  // The spec columns, in the flash header's order.
  const char* h = mission_log::kCsvHeader;
  while (column_count_ < kSpecColumns) {
    const size_t len = std::strcspn(h, ",\r");
    std::snprintf(columns_[column_count_++], kNameLen, "%.*s", static_cast<int>(len), h);
    h += len + 1;
  }
  stage_ = Stage::Scan;
}

void LogDump::abort() {
  if (stage_ == Stage::Idle) return;
  stage_ = Stage::Idle;
  writeLine("# DUMP_LOG aborted");
}

bool LogDump::addKeysOf(const char* json) {
  char buf[kDumpJsonLen];
  std::snprintf(buf, sizeof buf, "%s", json);
  Member m[kMaxColumns];
  const size_t n = members(buf, m, kMaxColumns);
  for (size_t i = 0; i < n; ++i) {
    bool known = false;
    for (size_t c = 0; c < column_count_ && !known; ++c) known = std::strcmp(columns_[c], m[i].key) == 0;
    if (known) continue;
    if (column_count_ == kMaxColumns) return false;
    std::snprintf(columns_[column_count_++], kNameLen, "%s", m[i].key);
  }
  return n > 0;
}

bool LogDump::rowFromPacket(const char* json, char* out, size_t cap) const {
  char buf[kDumpJsonLen];
  std::snprintf(buf, sizeof buf, "%s", json);
  Member m[kMaxColumns];
  const size_t n = members(buf, m, kMaxColumns);
  if (n == 0) return false;
  size_t used = 0;
  out[0] = '\0';
  for (size_t c = 0; c < column_count_; ++c) {
    const char* cell = "";
    for (size_t i = 0; i < n; ++i)
      if (std::strcmp(m[i].key, columns_[c]) == 0) cell = m[i].value;
    const char* quote = formulaStart(cell) && !isNumber(cell) ? "'" : "";
    const int k = std::snprintf(out + used, cap - used, "%s%s%s", c == 0 ? "" : ",", quote, cell);
    if (k < 0 || used + static_cast<size_t>(k) >= cap) return false;
    used += static_cast<size_t>(k);
  }
  return true;
}

void LogDump::tick(uint32_t now_ms) {
  mission_log::Record r;
  char json[kDumpJsonLen];
  if (stage_ == Stage::Scan) {
    for (uint32_t i = 0; i < kScanRowsPerTick; ++i) {
      if (!reader_.next(r)) {
        char header[kMaxColumns * kNameLen];
        size_t used = 0;
        for (size_t c = 0; c < column_count_; ++c)
          used += static_cast<size_t>(
              std::snprintf(header + used, sizeof header - used, "%s%s", c == 0 ? "" : ",", columns_[c]));
        writeLine(header);
        reader_.rewind();
        stage_ = Stage::Rows;
        return;
      }
      if (mission_log::formatJson(r, json, kReplyTextLen) > 0) {
        appendUtc(r, json, sizeof json);
        addKeysOf(json);
      }
    }
    return;
  }
  if (stage_ != Stage::Rows || now_ms - last_row_ms_ < kRowGapMs) return;
  last_row_ms_ = now_ms;
  for (;;) {
    if (!reader_.next(r)) {
      char done[96];
      std::snprintf(done, sizeof done, "# DUMP_LOG done: %lu rows, %lu unreadable row(s) skipped",
                    static_cast<unsigned long>(rows_), static_cast<unsigned long>(reader_.skipped()));
      writeLine(done);
      stage_ = Stage::Idle;
      return;
    }
    char row[kDumpJsonLen];
    if (mission_log::formatJson(r, json, kReplyTextLen) == 0) continue;
    appendUtc(r, json, sizeof json);
    if (!rowFromPacket(json, row, sizeof row)) continue;
    writeLine(row);
    ++rows_;
    return;
  }
}

}  // namespace fs::espa
