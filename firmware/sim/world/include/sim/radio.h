// The virtual ESP-NOW link between ESPA (on the float) and ESPB (at the station). Frames pass only
// while the float's antenna is out of the water; each transmission attempt can also be lost at
// random, in burst outages or by a scheduled fault. MAC semantics like ESP-NOW: send() only queues;
// the receiver gets the frame if any attempt's data frame got through; the sender sees Delivered only
// if a data frame AND its MAC ack got through within the driver's retries, else Failed (so the peer
// may have the frame while the sender believes it lost).
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "hal/radio.h"
#include "sim/params.h"
#include "sim/rng.h"

namespace fs::sim {

struct LinkStats {
  uint64_t sent[2] = {0, 0};       // frames queued by [ESPA, ESPB]
  uint64_t delivered[2] = {0, 0};  // peer received the frame
  uint64_t acked[2] = {0, 0};      // sender saw Delivered
  uint64_t failed[2] = {0, 0};     // sender saw Failed
  uint64_t refused[2] = {0, 0};    // send() returned false (radio off, queue full, bad size)
  uint64_t attempts_blocked_underwater = 0;
  uint64_t attempts_lost_random = 0;
  uint64_t attempts_lost_burst = 0;
  uint64_t attempts_lost_fault = 0;
  uint64_t rx_overflow = 0;
  uint64_t bursts = 0;
};

class VirtualLink {
 public:
  enum Side { Espa = 0, Espb = 1 };

  VirtualLink(const RadioParams& params, Rng rng);
  VirtualLink(const VirtualLink&) = delete;
  VirtualLink& operator=(const VirtualLink&) = delete;

  hal::Radio& endpoint(Side side) { return ends_[side]; }

  // Height of the antenna tip above the waterline (negative: submerged).
  void setAntennaClearance(double metres) { clearance_m_ = metres; }
  void setFaultDown(bool down) { fault_down_ = down; }
  void setLossRate(double rate) { p_.loss_rate = rate; }  // per attempt, antenna clear (a drill)
  double lossRate() const { return p_.loss_rate; }
  void setEndpointOff(Side side, bool off) { ends_[side].off = off; }  // OTA portal, reset
  void resetEndpoint(Side side);  // drops what the endpoint had queued (ESPA reset)
  void advance(double now_s);

  bool antennaClear() const { return clearance_m_ > 0.0; }
  bool up() const { return antennaClear() && !fault_down_ && !in_burst_; }
  int8_t rssiNow();
  const LinkStats& stats() const { return stats_; }

 private:
  struct Frame {
    std::vector<uint8_t> bytes;
    int8_t rssi;
  };
  struct Event {
    double at_s;
    uint64_t order;
    int from;
    bool arrival;  // true: frame reaches the peer; false: the sender's result is known
    bool delivered;
    uint64_t token;
    Frame frame;
  };
  class End : public hal::Radio {
   public:
    bool send(const uint8_t* data, size_t len) override;
    hal::SendResult sendResult() const override { return result; }
    size_t receive(uint8_t* buf, size_t cap) override;
    int8_t lastRssi() const override { return last_rssi; }

    VirtualLink* link = nullptr;
    int side = 0;
    bool off = false;
    hal::SendResult result = hal::SendResult::Idle;
    uint64_t last_token = 0;
    std::deque<Frame> rx;
    int8_t last_rssi = 0;
  };

  bool queue(int from, const uint8_t* data, size_t len);
  bool attemptPasses();
  void updateBurst(double now_s);

  RadioParams p_;
  Rng rng_;
  End ends_[2];
  std::vector<Event> events_;
  uint64_t order_ = 0;
  uint64_t next_token_ = 1;
  double now_s_ = 0.0;
  double clearance_m_ = 1.0;
  bool fault_down_ = false;
  bool in_burst_ = false;
  double burst_toggle_s_ = -1.0;
  LinkStats stats_;
};

}  // namespace fs::sim
