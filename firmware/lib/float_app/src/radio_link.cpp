#include "radio_link.h"

namespace fs::espa {

uint32_t RadioLink::send(const ReplyFrame& frame, uint32_t retry_window_ms, bool urgent) {
  if (count_ >= kCap) return 0;
  const uint32_t ticket = next_ticket_++;
  if (next_ticket_ == 0) next_ticket_ = 1;
  Entry e{frame, retry_window_ms, ticket};
  e.frame.send_id = static_cast<uint8_t>(ticket);  // the same on every resend of this entry
  if (urgent) {
    // Insert after the urgent entries already queued, ahead of the rest.
    for (int i = count_; i > urgent_; --i) queue_[(head_ + i) % kCap] = queue_[(head_ + i - 1) % kCap];
    queue_[(head_ + urgent_) % kCap] = e;
    ++urgent_;
  } else {
    queue_[(head_ + count_) % kCap] = e;
  }
  ++count_;
  const int slot = static_cast<int>(ticket % kResults);
  result_ticket_[slot] = ticket;
  result_[slot] = TxStatus::Pending;
  return ticket;
}

TxStatus RadioLink::status(uint32_t ticket) const {
  const int slot = static_cast<int>(ticket % kResults);
  if (ticket == 0 || result_ticket_[slot] != ticket) return TxStatus::Unknown;
  return result_[slot];
}

void RadioLink::cancel(uint32_t ticket) {
  if (status(ticket) != TxStatus::Pending) return;
  if (in_flight_ && current_.ticket == ticket) {
    finish(TxStatus::Failed);
    return;
  }
  for (int i = 0; i < count_; ++i) {
    if (queue_[(head_ + i) % kCap].ticket != ticket) continue;
    for (int k = i; k + 1 < count_; ++k) queue_[(head_ + k) % kCap] = queue_[(head_ + k + 1) % kCap];
    --count_;
    if (i < urgent_) --urgent_;
    break;
  }
  result_[ticket % kResults] = TxStatus::Failed;
}

void RadioLink::attempt() {
  attempt_queued_ = radio_.send(reinterpret_cast<const uint8_t*>(&current_.frame), sizeof current_.frame);
}

void RadioLink::finish(TxStatus s) {
  in_flight_ = false;
  const int slot = static_cast<int>(current_.ticket % kResults);
  if (result_ticket_[slot] == current_.ticket) result_[slot] = s;
}

void RadioLink::tick(uint32_t now_ms) {
  if (in_flight_) {
    const hal::SendResult r = attempt_queued_ ? radio_.sendResult() : hal::SendResult::Failed;
    const uint32_t elapsed = now_ms - started_ms_;
    if (r == hal::SendResult::Delivered) {
      finish(TxStatus::Delivered);
    } else if (r == hal::SendResult::Pending) {
      const uint32_t limit = current_.window_ms > kMinWaitMs ? current_.window_ms : kMinWaitMs;
      if (elapsed >= limit) finish(TxStatus::Failed);
    } else if (elapsed < current_.window_ms) {
      attempt();  // Failed (or not queued): resend within the window
    } else {
      finish(TxStatus::Failed);
    }
  }
  if (!in_flight_ && count_ > 0) {
    current_ = queue_[head_];
    head_ = (head_ + 1) % kCap;
    --count_;
    if (urgent_ > 0) --urgent_;
    in_flight_ = true;
    started_ms_ = now_ms;
    attempt();
  }
}

}  // namespace fs::espa
