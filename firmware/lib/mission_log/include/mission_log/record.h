// One mission-log record: a CSV row in FLASH_LOG_PATH and, on replay, one JSON data packet.
//
// CSV columns (contract/float_contract.json csv.flash_columns), in this order (the seed's seven
// first, extras after):
//   company_number,profile_id,time_s,pressure_kpa,depth_m,phase,sensor_depth_m,
//   seq,syringe_u,mission,kind,depth_top_m,depth_bottom_m,utc_ms,hil,current_ma,crc
// time_s      mission time since the pre-descent packet (one time base per file)
// depth_m     judge depth: of the float's bottom in the descent and deep hold (the rule's reference
//             there), of its top everywhere else; depth_top_m / depth_bottom_m are always explicit
// sensor_depth_m  raw depth of the pressure port below the surface zero
// seq         record sequence number, increasing across missions (never reused after CLEAR_SD)
// kind        pre_descent | judge (the 5-s packets) | sample (1 Hz) | event (phase outcomes, stops)
// utc_ms      unix time in ms when TIME_SYNC was received, else 0
// hil         1: written in HIL mode, the depths are the simulated pool's, not the Bar02's (rows
//             of older firmware have no hil column and read as 0); the JSON packet then has "hil":1
// current_ma  the float's current draw from the battery (INA219, whole mA, read once a second; 0 when
//             never read; rows of older firmware have no such column and read as 0). Not in the JSON
//             packet: a typical packet is within 20 characters of the frame's 240, and ref matters more
// crc         CRC-16/CCITT-FALSE (hex) of the row text before it: torn or damaged rows are skipped
// Column limits (below): the writer stores NaN as 0 and clamps to them; the reader rejects a row
// with a value outside them (damaged), so no stored value is read back as infinity or fits no packet.
#pragma once

#include <cstddef>
#include <cstdint>

#include "contract_gen.h"

namespace fs::mission_log {

// The contract's record kinds ('records'): pre_descent, judge, sample, event.
using RecordKind = record::Kind;

struct Record {
  char company[16] = {};
  uint16_t profile_id = 0;
  float time_s = 0;
  float pressure_kpa = 0;
  float depth_m = 0;
  char phase[40] = {};  // [a-z0-9_:.=+-], no commas
  float sensor_depth_m = 0;
  uint32_t seq = 0;
  float syringe_u = 0;
  uint16_t mission = 0;
  RecordKind kind = RecordKind::Sample;
  float depth_top_m = 0;
  float depth_bottom_m = 0;
  uint64_t utc_ms = 0;
  bool hil = false;
  float current_ma = 0;
};

inline constexpr const char* kCsvHeader = csv::kFlashHeader;  // the contract's flash_columns
inline constexpr size_t kMaxRowLen = 200;

inline constexpr double kMaxTimeS = 1e7;  // time_s in [0, 1e7] (the ms clock wraps at 4.3e6 s)
inline constexpr double kMinPressureKpa = -1e4;
inline constexpr double kMaxPressureKpa = 1e5;
inline constexpr double kMaxAbsDepthM = 1e4;     // depth_m, sensor_depth_m, depth_top_m, depth_bottom_m
inline constexpr double kMaxAbsSyringeU = 10;    // syringe_u (0..1 in the travel)
inline constexpr double kMaxAbsCurrentMa = 1e5;  // current_ma (the INA219 reads +-3200 mA)

const char* kindName(RecordKind kind);

// Copies `text` into the record's phase, replacing any character outside [a-z0-9_:.=+-] by '_'.
void setPhase(Record& r, const char* text);
void setCompany(Record& r, const char* text);

// Formats the CSV row including the CRC and "\r\n"; returns its length (0 when it does not fit).
size_t formatCsvRow(const Record& r, char* buf, size_t cap);
// Parses one row (without its line ending). False for the header, a torn row, a bad CRC or a wrong
// field count.
bool parseCsvRow(const char* line, size_t len, Record& out);
// The replay JSON packet: the CSV's fields plus "ref" (the frame of depth_m: "bottom" or "top"), at most
// cap-1 characters: utc_ms is left out and then the phase shortened when the packet would not fit a
// ReplyFrame (and, for values near their limits, sensor_depth_m and syringe_u). Returns its length
// (0: it fits no frame of `cap`; a parsed row always fits kReplyTextLen).
size_t formatJson(const Record& r, char* buf, size_t cap);

uint16_t crc16(const char* data, size_t len);

}  // namespace fs::mission_log
