#include "replay_job.h"

#include <cstdio>

#include "mission_log/record.h"

namespace fs::espa {

void ReplayJob::start(const CommandFrame& cmd, uint32_t now_ms) {
  // LISTENING_FROM resumes a download: the station already holds every record before from_seq.
  int32_t from = 0;
  if (cmd.command == static_cast<uint8_t>(Cmd::ListeningFrom)) from = args::ListeningFrom::of(cmd).from_seq;
  if (cmd.command == static_cast<uint8_t>(Cmd::LogFetch)) from = args::LogFetch::of(cmd).from_seq;
  from_seq_ = from > 0 ? static_cast<uint32_t>(from) : 0;
  reader_.rewind();
  ticket_ = 0;
  counting_ = true;
  sending_stop_ = false;
  last_seq_ = 0;
  sent_ = 0;
  total_records_ = 0;
  total_bytes_ = 0;
  waiting_gap_ = false;
  last_send_ms_ = now_ms;
  count();
}

bool ReplayJob::sends(const mission_log::Record& r) const {
  if (r.seq < from_seq_) return false;
  return rows_ == Rows::FullLog || record::replayed(r.kind);  // LISTENING: the contract's replayed kinds
}

size_t ReplayJob::packetFor(const mission_log::Record& r) {
  if (!sends(r)) return 0;
  return mission_log::formatJson(r, text_, sizeof text_);
}

bool ReplayJob::count() {
  mission_log::Record r;
  for (uint32_t rows = 0; rows < kCountRowsPerTick; ++rows) {
    if (!reader_.next(r)) {
      counting_ = false;
      reader_.rewind();
      // ESPB prints each packet as one line ending "\r\n": the bytes the station will receive.
      std::snprintf(text_, sizeof text_, "%s %lu %lu", kDataTotal, static_cast<unsigned long>(total_records_),
                    static_cast<unsigned long>(total_bytes_));
      ticket_ = ctx_.sendData(text_, kPacketRetryMs);
      return true;
    }
    const size_t n = packetFor(r);
    if (n == 0) continue;
    ++total_records_;
    total_bytes_ += static_cast<uint32_t>(n + 2);
  }
  return false;
}

bool ReplayJob::sendNext(uint32_t now_ms) {
  mission_log::Record r;
  while (reader_.next(r)) {
    if (r.seq > last_seq_) last_seq_ = r.seq;
    if (!sends(r)) continue;
    if (packetFor(r) == 0) {  // never silently: say which one
      ctx_.event("%s: record seq %lu (%s) fits no packet, left out", name(),
                 static_cast<unsigned long>(r.seq), mission_log::kindName(r.kind));
      continue;
    }
    ticket_ = ctx_.sendData(text_, kPacketRetryMs);
    last_send_ms_ = now_ms;
    ++sent_;
    return true;
  }
  sending_stop_ = true;
  std::snprintf(text_, sizeof text_, "%s", kStopData);
  ticket_ = ctx_.sendData(text_, kPacketRetryMs);
  return true;
}

bool ReplayJob::tick(uint32_t now_ms) {
  if (counting_) {
    count();
    last_send_ms_ = now_ms;
    return false;
  }
  if (waiting_gap_) {
    if (now_ms - last_send_ms_ < kMinGapMs) return false;
    waiting_gap_ = false;
    sendNext(now_ms);
    return false;
  }
  if (ticket_ == 0) {  // the radio queue was full: try the same packet again
    ticket_ = ctx_.sendData(text_, kPacketRetryMs);
    return false;
  }
  const TxStatus s = ctx_.link.status(ticket_);
  if (s == TxStatus::Pending) return false;
  if (s != TxStatus::Delivered) {
    ctx_.event("%s aborted: packet %lu not delivered; data kept, send %s <next seq> again", name(),
               static_cast<unsigned long>(sent_), rows_ == Rows::FullLog ? "LOG_FETCH" : "LISTENING_FROM");
    return true;
  }
  if (sending_stop_) {
    if (reader_.skipped() > 0) {
      ctx_.event("%s skipped %lu unreadable row(s) (torn or damaged)", name(),
                 static_cast<unsigned long>(reader_.skipped()));
    }
    if (rows_ == Rows::FullLog) {
      ctx_.event("LOG_FETCH complete from seq %lu: %lu row(s), samples included",
                 static_cast<unsigned long>(from_seq_), static_cast<unsigned long>(sent_));
      return true;
    }
    ctx_.log.markDownloaded(last_seq_);
    if (from_seq_ > 0) {
      ctx_.event("LISTENING complete from seq %lu: %lu packet(s), log marked downloaded",
                 static_cast<unsigned long>(from_seq_), static_cast<unsigned long>(sent_));
    } else {
      ctx_.event("LISTENING complete: %lu packet(s), log marked downloaded",
                 static_cast<unsigned long>(sent_));
    }
    return true;
  }
  waiting_gap_ = true;
  return false;
}

void ReplayJob::abort(uint32_t) {}

}  // namespace fs::espa
