// DUMP_LOG on ESPA's USB console: the flash log as CSV for a team that has only a USB cable, with
// the station's export columns (server/float_station/export.py): the spec's seven columns, which
// are the first seven of the flash header (mission_log::kCsvHeader), then every other key of the
// records' replay packets (mission_log::formatJson, what the station stores) in first-seen order,
// plus utc_ms where the radio left it out (the export adds it too), cells made formula-safe the
// same way. Unlike a download it includes the 1-Hz sample rows.
//
// Non-blocking: a first pass collects the columns (kScanRowsPerTick rows a tick), then one row
// goes out every kRowGapMs, so the console's TX buffer never blocks the loop and STOP stays live.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/console.h"
#include "mission_log/mission_log.h"

namespace fs::espa {

class LogDump {
 public:
  static constexpr size_t kMaxColumns = 24;
  static constexpr size_t kNameLen = 24;
  static constexpr uint32_t kScanRowsPerTick = 16;
  static constexpr uint32_t kRowGapMs = 20;

  LogDump(const mission_log::MissionLog& log, hal::Console& console) : reader_(log), console_(console) {}
  void start(uint32_t now_ms);
  bool active() const { return stage_ != Stage::Idle; }
  void abort();
  void tick(uint32_t now_ms);

  // One replay packet as a CSV row in `columns` order (exposed for tests): false if it is not a flat
  // JSON object of the float's form.
  bool rowFromPacket(const char* json, char* out, size_t cap) const;

 private:
  enum class Stage : uint8_t { Idle, Scan, Rows };
  bool addKeysOf(const char* json);
  void writeLine(const char* text);

  mission_log::MissionLog::Reader reader_;
  hal::Console& console_;
  Stage stage_ = Stage::Idle;
  char columns_[kMaxColumns][kNameLen] = {};
  size_t column_count_ = 0;
  uint32_t rows_ = 0;
  uint32_t last_row_ms_ = 0;
};

}  // namespace fs::espa
