// ESPA's side of the radio: one frame in flight at a time (the HAL reports the result of the last
// queued frame only), a small queue with ACKs and errors ahead of logs, retries within a window,
// and a result per ticket so callers (commit on delivered ACK, replay, auto-mode watchdog) can ask
// what happened to their frame.
#pragma once

#include <cstdint>

#include "float_common.h"
#include "hal/radio.h"

namespace fs::espa {

enum class TxStatus : uint8_t { Pending, Delivered, Failed, Unknown };

class RadioLink {
 public:
  explicit RadioLink(hal::Radio& radio) : radio_(radio) {}

  // Queues a frame. `retry_window_ms`: keep resending a failed frame until this long after its
  // first attempt (0 = one attempt); a frame still unconfirmed after max(window, kMinWaitMs) fails.
  // `urgent` frames go ahead of the others. Returns a ticket (never 0), or 0 when the queue is full.
  uint32_t send(const ReplyFrame& frame, uint32_t retry_window_ms, bool urgent);
  TxStatus status(uint32_t ticket) const;
  // Stops a frame: dropped from the queue, or no further attempts if in flight (one already on the
  // air may still land). Its status becomes Failed.
  void cancel(uint32_t ticket);
  void tick(uint32_t now_ms);
  bool idle() const { return !in_flight_ && count_ == 0; }
  int queued() const { return count_ + (in_flight_ ? 1 : 0); }

  static constexpr uint32_t kMinWaitMs = 200;

 private:
  struct Entry {
    ReplyFrame frame;
    uint32_t window_ms;
    uint32_t ticket;
  };
  static constexpr int kCap = 8;
  static constexpr int kResults = 32;

  void finish(TxStatus s);
  void attempt();

  hal::Radio& radio_;
  Entry queue_[kCap] = {};
  int head_ = 0;
  int count_ = 0;
  int urgent_ = 0;  // urgent entries at the head of the queue, in their order of arrival
  bool in_flight_ = false;
  Entry current_ = {};
  uint32_t started_ms_ = 0;
  bool attempt_queued_ = false;
  uint32_t next_ticket_ = 1;
  uint32_t result_ticket_[kResults] = {};
  TxStatus result_[kResults] = {};
};

}  // namespace fs::espa
