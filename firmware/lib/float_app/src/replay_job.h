// LISTENING: replays the mission log as JSON data packets (pre-descent, judge and event rows; the
// 1 Hz samples stay in the CSV), then STOP_DATA. Each packet is retried for up to 300 ms and the
// next one waits for its delivery; a packet that cannot be delivered ends the replay without
// STOP_DATA, logged, and has-data stays set. Only a complete replay whose STOP_DATA was delivered
// marks the log downloaded. LISTENING_FROM from_seq replays only the records with seq >= from_seq (the
// station resumes a download from the last record it holds); its complete replay marks the log
// downloaded too, since the station holds the rest.
//
// Both first send the replay's total, `DATA_TOTAL <records> <bytes>` (kDataTotal, from the contract),
// so the station can show n / N and an ETA. Counting reads the log once before the replay, a few rows
// per tick (the job never blocks, STOP still ends it at once); the total uses the same filter and the
// same JSON formatting as the replay itself, so it is exact.
//
// LOG_FETCH from_seq (the full-log instance) is the same replay over every row, the 1-Hz samples
// included: the whole flash log over the radio for the fit, resumed by seq like LISTENING_FROM. It
// leaves the downloaded mark alone: the mission's download is LISTENING's (judge packets), and a
// float whose mission was never downloaded must keep saying it has data.
#pragma once

#include "context.h"
#include "job.h"

namespace fs::espa {

class ReplayJob final : public Job {
 public:
  enum class Rows : uint8_t { Mission, FullLog };
  explicit ReplayJob(Context& ctx, Rows rows = Rows::Mission) : ctx_(ctx), reader_(ctx.log), rows_(rows) {}
  const char* name() const override { return rows_ == Rows::FullLog ? "LOG_FETCH" : "LISTENING"; }
  LEDState led() const override { return LEDState::COMMUNICATION; }
  void start(const CommandFrame& cmd, uint32_t now_ms) override;
  bool tick(uint32_t now_ms) override;
  void abort(uint32_t now_ms) override;

  static constexpr uint32_t kPacketRetryMs = 300;
  static constexpr uint32_t kMinGapMs = 20;          // lets ESPB's 115200-baud USB keep up
  static constexpr uint32_t kCountRowsPerTick = 16;  // rows read per tick while counting the total

 private:
  bool count();  // one slice of the counting pass; true when the total was sent
  bool sendNext(uint32_t now_ms);
  // Formats record `r` into text_ when the replay sends it; the packet's length, 0 when it does not.
  size_t packetFor(const mission_log::Record& r);
  bool sends(const mission_log::Record& r) const;

  Context& ctx_;
  mission_log::MissionLog::Reader reader_;
  Rows rows_;
  uint32_t ticket_ = 0;
  bool counting_ = false;  // the counting pass before the total is sent
  bool sending_stop_ = false;
  uint32_t last_seq_ = 0;
  uint32_t from_seq_ = 0;  // 0 = the whole log
  uint32_t sent_ = 0;
  uint32_t total_records_ = 0;
  uint32_t total_bytes_ = 0;
  uint32_t last_send_ms_ = 0;
  bool waiting_gap_ = false;
  char text_[kReplyTextLen] = {};  // the packet in flight (resent when the queue was full)
};

}  // namespace fs::espa
