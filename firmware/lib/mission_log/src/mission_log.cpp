#include "mission_log/mission_log.h"

#include <cstdio>
#include <cstring>

namespace fs::mission_log {
namespace {

constexpr const char* kStateKey = "log_state";
constexpr uint32_t kStateMagic = 0x4D4C4731;    // "MLG1"
constexpr const char* kTornSeal = "~torn\r\n";  // '~' is no hex digit: the CRC check rejects the row

struct PersistedState {
  uint32_t magic;
  uint32_t acked_seq;
  uint32_t seq_floor;
  uint16_t mission;
  uint16_t reserved;
};

}  // namespace

MissionLog::MissionLog(hal::FileStore& files, hal::KeyValueStore& settings, const char* path)
    : files_(files), settings_(settings), path_(path) {
  std::snprintf(prev_path_, sizeof prev_path_, "%s.prev", path);
}

void MissionLog::persist() {
  const PersistedState s{kStateMagic, acked_seq_, seq_floor_, mission_, 0};
  settings_.put(kStateKey, &s, sizeof s);
}

void MissionLog::scan() {
  last_seq_ = 0;
  records_ = 0;
  torn_rows_ = 0;
  Reader reader(*this);
  Record r;
  last_time_s_ = 0;
  while (reader.next(r)) {
    ++records_;
    if (r.seq > last_seq_) {
      last_seq_ = r.seq;
      last_time_s_ = r.time_s;
    }
  }
  torn_rows_ = reader.skipped();
}

void MissionLog::begin() {
  PersistedState s{};
  if (settings_.get(kStateKey, &s, sizeof s) == sizeof s && s.magic == kStateMagic) {
    acked_seq_ = s.acked_seq;
    seq_floor_ = s.seq_floor;
    mission_ = s.mission;
  }
  scan();
  // A power loss mid-write leaves a row without its line ending. It was skipped by the scan, so it
  // must stay skipped: a bare "\r\n" would revive a row that lacked only that (and its seq would be
  // reused by the next append). The seal puts a non-hex character into its CRC field, which no
  // replay accepts, then closes the line so the next append starts a clean row.
  const long size = files_.size(path_);
  if (size > 0) {
    char last = '\n';
    files_.read(path_, static_cast<size_t>(size - 1), &last, 1);
    if (last != '\n') files_.append(path_, kTornSeal, std::strlen(kTornSeal));
  }
}

uint16_t MissionLog::startMission() {
  if (!hasUnsentData() && files_.size(path_) >= 0) {
    files_.rename(path_, prev_path_);
    if (last_seq_ > seq_floor_) seq_floor_ = last_seq_;
    last_seq_ = 0;
    last_time_s_ = 0;
    records_ = 0;
    torn_rows_ = 0;
  }
  if (files_.size(path_) <= 0) files_.append(path_, kCsvHeader, std::strlen(kCsvHeader));
  mission_ = static_cast<uint16_t>(mission_ + 1);
  persist();
  return mission_;
}

bool MissionLog::append(Record& r) {
  const uint32_t base = last_seq_ > seq_floor_ ? last_seq_ : seq_floor_;
  r.seq = (base > acked_seq_ ? base : acked_seq_) + 1;
  r.mission = mission_;
  r.hil = hil_;
  char row[kMaxRowLen + 8];
  const size_t n = formatCsvRow(r, row, sizeof row);
  if (n == 0) return false;
  if (files_.size(path_) <= 0) files_.append(path_, kCsvHeader, std::strlen(kCsvHeader));
  if (!files_.append(path_, row, n)) return false;
  last_seq_ = r.seq;
  last_time_s_ = r.time_s;
  ++records_;
  return true;
}

bool MissionLog::clear() {
  files_.remove(path_);
  files_.remove(prev_path_);
  const uint32_t newest = last_seq_ > seq_floor_ ? last_seq_ : seq_floor_;
  seq_floor_ = newest > acked_seq_ ? newest : acked_seq_;
  acked_seq_ = seq_floor_;
  last_seq_ = 0;
  records_ = 0;
  torn_rows_ = 0;
  persist();
  return files_.size(path_) < 0;
}

void MissionLog::markDownloaded(uint32_t through_seq) {
  if (through_seq <= acked_seq_) return;
  acked_seq_ = through_seq;
  persist();
}

bool MissionLog::Reader::next(Record& out) {
  char buf[kMaxRowLen + 2];
  for (;;) {
    const size_t n = log_.files_.read(log_.path_, offset_, buf, sizeof buf);
    if (n == 0) return false;
    size_t nl = 0;
    while (nl < n && buf[nl] != '\n') ++nl;
    if (nl == n) {
      if (n < sizeof buf) {  // torn last row: no line ending before the end of the file
        offset_ += n;
        ++skipped_;
        return false;
      }
      offset_ += n;  // an overlong line: skip it in pieces until its end
      ++skipped_;
      continue;
    }
    offset_ += nl + 1;
    if (nl == 0 || (nl == 1 && buf[0] == '\r')) continue;
    if (std::strncmp(buf, "company_number,", 15) == 0) continue;  // header
    if (parseCsvRow(buf, nl, out)) return true;
    ++skipped_;
  }
}

}  // namespace fs::mission_log
