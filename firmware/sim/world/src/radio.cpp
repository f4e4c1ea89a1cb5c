#include "sim/radio.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace fs::sim {

namespace {
constexpr size_t kMaxFrame = 250;  // ESP-NOW v1 payload
constexpr size_t kRxQueue = 32;
constexpr size_t kTxInFlight = 16;
}  // namespace

VirtualLink::VirtualLink(const RadioParams& params, Rng rng) : p_(params), rng_(rng) {
  for (int s = 0; s < 2; ++s) {
    ends_[s].link = this;
    ends_[s].side = s;
  }
}

int8_t VirtualLink::rssiNow() {
  const double frac = std::clamp(clearance_m_ / std::max(1e-3, p_.antenna_above_top_m), 0.0, 1.0);
  const double dbm =
      p_.rssi_edge_dbm + (p_.rssi_clear_dbm - p_.rssi_edge_dbm) * frac + rng_.normal(p_.rssi_noise_db);
  return static_cast<int8_t>(std::clamp(std::lround(dbm), -127L, -1L));
}

bool VirtualLink::attemptPasses() {
  if (fault_down_) {
    ++stats_.attempts_lost_fault;
    return false;
  }
  if (!antennaClear()) {
    ++stats_.attempts_blocked_underwater;
    return false;
  }
  if (in_burst_) {
    ++stats_.attempts_lost_burst;
    return false;
  }
  double loss = p_.loss_rate;
  if (p_.edge_loss_height_m > 0.0 && clearance_m_ < p_.edge_loss_height_m) {
    loss += (1.0 - loss) * (1.0 - clearance_m_ / p_.edge_loss_height_m);  // barely out: mostly lost
  }
  if (rng_.chance(loss)) {
    ++stats_.attempts_lost_random;
    return false;
  }
  return true;
}

bool VirtualLink::queue(int from, const uint8_t* data, size_t len) {
  End& src = ends_[from];
  size_t in_flight = 0;
  for (const Event& e : events_) in_flight += (e.from == from && !e.arrival) ? 1 : 0;
  if (src.off || len == 0 || len > kMaxFrame || in_flight >= kTxInFlight) {
    ++stats_.refused[from];
    return false;
  }
  ++stats_.sent[from];
  const uint64_t token = next_token_++;
  const double attempt_s = std::max(0.0, p_.latency_ms) / 1000.0;
  bool peer_got = false;
  bool acked = false;
  int attempts = 0;
  double arrival_s = 0.0;
  for (int i = 0; i <= std::max(0, p_.mac_retries) && !acked; ++i) {
    ++attempts;
    if (!attemptPasses()) continue;
    if (!peer_got) {
      peer_got = true;
      arrival_s = now_s_ + attempt_s * attempts;
    }
    acked = attemptPasses();  // the MAC ack travels the same water
  }
  Frame frame{std::vector<uint8_t>(data, data + len), rssiNow()};
  if (peer_got) events_.push_back({arrival_s, order_++, from, true, true, token, frame});
  events_.push_back({now_s_ + attempt_s * attempts, order_++, from, false, acked, token, Frame{}});
  src.last_token = token;
  src.result = hal::SendResult::Pending;
  return true;
}

void VirtualLink::updateBurst(double now_s) {
  if (p_.burst_per_min <= 0.0) {
    in_burst_ = false;
    return;
  }
  if (burst_toggle_s_ < 0.0) burst_toggle_s_ = now_s + rng_.exponential(60.0 / p_.burst_per_min);
  while (now_s >= burst_toggle_s_) {
    in_burst_ = !in_burst_;
    if (in_burst_) ++stats_.bursts;
    burst_toggle_s_ += in_burst_ ? rng_.exponential(std::max(1e-3, p_.burst_mean_s))
                                 : rng_.exponential(60.0 / p_.burst_per_min);
  }
}

void VirtualLink::advance(double now_s) {
  now_s_ = now_s;
  updateBurst(now_s);
  if (events_.empty()) return;
  std::vector<Event> due;
  for (auto it = events_.begin(); it != events_.end();) {
    if (it->at_s <= now_s) {
      due.push_back(std::move(*it));
      it = events_.erase(it);
    } else {
      ++it;
    }
  }
  std::sort(due.begin(), due.end(), [](const Event& a, const Event& b) {
    return a.at_s != b.at_s ? a.at_s < b.at_s : a.order < b.order;
  });
  for (Event& e : due) {
    End& src = ends_[e.from];
    if (e.arrival) {
      End& dst = ends_[1 - e.from];
      if (dst.off) continue;
      ++stats_.delivered[e.from];
      if (dst.rx.size() >= kRxQueue) {
        ++stats_.rx_overflow;
        continue;
      }
      dst.rx.push_back(std::move(e.frame));
    } else {
      ++(e.delivered ? stats_.acked : stats_.failed)[e.from];
      if (e.token == src.last_token)
        src.result = e.delivered ? hal::SendResult::Delivered : hal::SendResult::Failed;
    }
  }
}

void VirtualLink::resetEndpoint(Side side) {
  End& end = ends_[side];
  end.rx.clear();
  end.result = hal::SendResult::Idle;
  end.last_token = 0;
  end.last_rssi = 0;
  events_.erase(
      std::remove_if(events_.begin(), events_.end(), [&](const Event& e) { return e.from == side; }),
      events_.end());
}

bool VirtualLink::End::send(const uint8_t* data, size_t len) {
  return link->queue(side, data, len);
}

size_t VirtualLink::End::receive(uint8_t* buf, size_t cap) {
  if (rx.empty()) return 0;
  Frame f = std::move(rx.front());
  rx.pop_front();
  last_rssi = f.rssi;
  const size_t n = std::min(cap, f.bytes.size());
  std::memcpy(buf, f.bytes.data(), n);
  return n;
}

}  // namespace fs::sim
