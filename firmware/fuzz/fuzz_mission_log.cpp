// The mission log's CSV replay (fs::mission_log) on arbitrary flash contents: torn rows, quotes,
// stray commas, NULs, overlong lines. Invariants: no crash or overread; every row the reader
// returns re-formats to a row that parses back to the same record; its replay JSON is one valid
// object that fits a ReplyFrame; after begin() a new record appends whole and is the last one
// replayed, with a seq above every stored one (nothing on flash can make a row vanish or a seq
// repeat).
//
// The first byte picks the mode: even = the bytes are the log file; odd = the bytes are one row
// whose CRC field is recomputed, so the fuzzer gets past the CRC into the field parsers.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "fuzz_support.h"
#include "mission_log/mission_log.h"
#include "mission_log/record.h"
#include "support/fakes.h"

namespace {

using fs::mission_log::Record;

constexpr const char* kPath = "/log.csv";

bool sameFloat2(float a, float b) {  // the CSV keeps two decimals
  return std::fabs(static_cast<double>(a) - static_cast<double>(b)) <= 0.0051 + 1e-6 * std::fabs(a);
}

void checkRecord(const Record& r) {
  FUZZ_CHECK(strnlen(r.company, sizeof r.company) < sizeof r.company, "company unterminated");
  FUZZ_CHECK(strnlen(r.phase, sizeof r.phase) < sizeof r.phase, "phase unterminated");
  for (const char* c = r.phase; *c != '\0'; ++c) {
    FUZZ_CHECK(std::strchr("abcdefghijklmnopqrstuvwxyz0123456789_:.=+-", *c) != nullptr, "phase char 0x%02x",
               static_cast<unsigned char>(*c));
  }

  // A stored value that no float holds (e.g. time_s 1e39) must be rejected, not read as infinity
  // and replayed as 0.00 (known defect log_float_range).
  const bool finite = std::isfinite(r.time_s) && std::isfinite(r.pressure_kpa) && std::isfinite(r.depth_m) &&
                      std::isfinite(r.sensor_depth_m) && std::isfinite(r.syringe_u) &&
                      std::isfinite(r.depth_top_m) && std::isfinite(r.depth_bottom_m);
  if (!finite && fs::fuzz::tolerated("log_float_range")) return;
  FUZZ_CHECK(finite, "parseCsvRow returned a non-finite value (time_s %g, depth_m %g)",
             static_cast<double>(r.time_s), static_cast<double>(r.depth_m));

  char row[fs::mission_log::kMaxRowLen + 8];
  const size_t n = fs::mission_log::formatCsvRow(r, row, sizeof row);
  if (n > 0) {
    Record back;
    FUZZ_CHECK(fs::mission_log::parseCsvRow(row, n, back), "re-formatted row does not parse: %.*s",
               static_cast<int>(n), row);
    FUZZ_CHECK(std::strcmp(back.company, r.company) == 0 && std::strcmp(back.phase, r.phase) == 0 &&
                   back.seq == r.seq && back.profile_id == r.profile_id && back.mission == r.mission &&
                   back.kind == r.kind && back.utc_ms == r.utc_ms,
               "row does not round-trip: %.*s", static_cast<int>(n), row);
    FUZZ_CHECK(sameFloat2(back.time_s, r.time_s) && sameFloat2(back.depth_m, r.depth_m) &&
                   sameFloat2(back.depth_top_m, r.depth_top_m) &&
                   sameFloat2(back.depth_bottom_m, r.depth_bottom_m),
               "floats do not round-trip: %.*s", static_cast<int>(n), row);
  }

  char json[fs::kReplyTextLen];
  const size_t j = fs::mission_log::formatJson(r, json, sizeof json);
  // Same defect: an absurd stored value (3.9e37 s) makes a packet that no frame holds, and the
  // replay then skips the record silently.
  const bool absurd = std::fabs(r.time_s) > 1e7f || std::fabs(r.pressure_kpa) > 1e7f ||
                      std::fabs(r.depth_m) > 1e7f || std::fabs(r.sensor_depth_m) > 1e7f ||
                      std::fabs(r.syringe_u) > 1e7f || std::fabs(r.depth_top_m) > 1e7f ||
                      std::fabs(r.depth_bottom_m) > 1e7f;
  if (j == 0 && absurd && fs::fuzz::tolerated("log_float_range")) return;
  FUZZ_CHECK(j > 0 && j < sizeof json, "replay packet of %zu bytes does not fit a frame", j);
  FUZZ_CHECK(std::strlen(json) == j, "replay packet length wrong");
  FUZZ_CHECK(fs::fuzz::isJsonObject(json, j), "replay packet is not one JSON object: %s", json);
}

void fuzzFile(const uint8_t* data, size_t size) {
  fs::test::MemFileStore files;
  fs::test::MemKeyValue settings;
  files.files[kPath] = std::string(reinterpret_cast<const char*>(data), size);

  // Known defect log_torn_row: a last row that lacks only its line ending is skipped by the scan
  // but replayed after begin() closes it, so the seq counter misses it. Tolerable by name only for
  // files that end without '\n'.
  const bool skip_seq_checks = size > 0 && data[size - 1] != '\n' && fs::fuzz::tolerated("log_torn_row");

  fs::mission_log::MissionLog log(files, settings, kPath);
  log.begin();
  const std::string& after = files.files[kPath];
  FUZZ_CHECK(after.compare(0, size, reinterpret_cast<const char*>(data), size) == 0,
             "begin() changed stored bytes");
  if (!after.empty()) FUZZ_CHECK(after.back() == '\n', "begin() left the file without a line ending");

  uint32_t rows = 0, max_seq = 0;
  {
    fs::mission_log::MissionLog::Reader reader(log);
    Record r;
    while (reader.next(r)) {
      checkRecord(r);
      ++rows;
      if (r.seq > max_seq) max_seq = r.seq;
      FUZZ_CHECK(rows <= size, "more records than bytes");
    }
  }
  if (skip_seq_checks) return;
  FUZZ_CHECK(rows == log.recordCount(), "scan counted %u records, replay gave %u", log.recordCount(), rows);
  FUZZ_CHECK(max_seq == log.lastSeq(), "lastSeq %u but the newest stored seq is %u", log.lastSeq(), max_seq);

  // A new record after whatever is on flash: appended whole, replayed last, with a fresh seq.
  Record fresh;
  fs::mission_log::setCompany(fresh, "EX01");
  fs::mission_log::setPhase(fresh, "hold_deep");
  fresh.time_s = 12.5f;
  fresh.kind = fs::mission_log::RecordKind::Judge;
  FUZZ_CHECK(log.append(fresh), "append failed");
  FUZZ_CHECK(fresh.seq > max_seq, "new seq %u not above stored %u", fresh.seq, max_seq);

  fs::mission_log::MissionLog::Reader reader(log);
  Record r, last;
  uint32_t count = 0;
  while (reader.next(r)) {
    last = r;
    ++count;
  }
  FUZZ_CHECK(count == rows + 1, "after one append the replay has %u records, expected %u", count, rows + 1);
  FUZZ_CHECK(last.seq == fresh.seq && std::strcmp(last.phase, "hold_deep") == 0,
             "the appended record is not replayed last (last seq %u, appended %u)", last.seq, fresh.seq);
}

void fuzzRow(const uint8_t* data, size_t size) {
  std::string row(reinterpret_cast<const char*>(data), size);
  const size_t comma = row.rfind(',');
  if (comma != std::string::npos) {
    char crc[8];
    std::snprintf(crc, sizeof crc, "%04X",
                  static_cast<unsigned>(fs::mission_log::crc16(row.data(), comma + 1)));
    row.replace(comma + 1, std::string::npos, crc);
  }
  Record r;
  if (fs::mission_log::parseCsvRow(row.data(), row.size(), r)) checkRecord(r);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  if ((data[0] & 1) == 0) {
    fuzzFile(data + 1, size - 1);
  } else {
    fuzzRow(data + 1, size - 1);
  }
  return 0;
}
