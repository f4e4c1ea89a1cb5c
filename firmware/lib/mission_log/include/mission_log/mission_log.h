// The flash mission log: append-only CSV rows (record.h) in one file, a reader for replay that
// skips torn or damaged rows, and the persisted "has unsent data" state.
//
// has-data = the file holds a record newer than the last one the station confirmed receiving
// (a complete, delivered LISTENING replay). It is derived from the file and one small key-value
// entry, so it survives a reboot and returns with the next mission. A new mission appends to the
// file while it still holds unsent data (nothing unsent is ever wiped except by CLEAR_SD); once
// everything was downloaded the next mission starts a fresh file and the old one is kept as
// `<path>.prev`.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/storage.h"
#include "mission_log/record.h"

namespace fs::mission_log {

class MissionLog {
 public:
  MissionLog(hal::FileStore& files, hal::KeyValueStore& settings, const char* path);

  // Scans the file (last seq, torn tail) and loads the confirmed-download mark. A torn last row is
  // sealed ("~torn\r\n": it stays unreadable, so it is never replayed and its seq never counted) so
  // later appends stay whole.
  void begin();

  // Starts a mission: rotates a fully downloaded file away, writes the header when the file is new,
  // returns the new mission number.
  uint16_t startMission();
  // Assigns the next seq and appends; false when the flash write failed (logging goes on).
  bool append(Record& r);
  // HIL mode: every record appended while set is marked hil (its depths are simulated).
  void setHil(bool hil) { hil_ = hil; }
  bool hil() const { return hil_; }
  bool clear();  // CLEAR_SD: removes the log (and .prev); seq keeps counting

  bool hasUnsentData() const { return last_seq_ > acked_seq_; }
  uint32_t lastSeq() const { return last_seq_; }
  float lastTimeS() const { return last_time_s_; }  // mission time of the newest record (0: none)
  uint32_t recordCount() const { return records_; }
  uint32_t tornRows() const { return torn_rows_; }
  uint16_t mission() const { return mission_; }
  // Called after a complete delivered replay that ended with the record `through_seq`.
  void markDownloaded(uint32_t through_seq);
  const char* path() const { return path_; }

  // Sequential reader over the rows (header and unreadable rows skipped and counted).
  class Reader {
   public:
    explicit Reader(const MissionLog& log) : log_(log) {}
    bool next(Record& out);  // false at the end
    void rewind() {
      offset_ = 0;
      skipped_ = 0;
    }
    uint32_t skipped() const { return skipped_; }

   private:
    const MissionLog& log_;
    size_t offset_ = 0;
    uint32_t skipped_ = 0;
  };

 private:
  void persist();
  void scan();

  hal::FileStore& files_;
  hal::KeyValueStore& settings_;
  const char* path_;
  char prev_path_[64] = {};
  bool hil_ = false;
  uint32_t last_seq_ = 0;   // newest record in the file (0: none)
  uint32_t acked_seq_ = 0;  // newest record the station confirmed
  uint32_t seq_floor_ = 0;  // seqs below this were used before a rotation or CLEAR_SD
  uint32_t records_ = 0;
  float last_time_s_ = 0;
  uint32_t torn_rows_ = 0;
  uint16_t mission_ = 0;
};

}  // namespace fs::mission_log
