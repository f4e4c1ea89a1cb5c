// Auto Mode's connection-loss debounce. The link counts as lost only when every idle heartbeat for
// kLossMs has failed and at least kLossMisses failed in a row (500 ms heartbeats: 20 misses over
// 10 s); one delivered frame resets it. A deck glitch, a person walking past the antenna or ESPB
// rebooting (a few seconds) never starts a dive — the seed's single missed heartbeat did.
#pragma once

#include <cstdint>

namespace fs::espa {

class LinkWatch {
 public:
  static constexpr uint32_t kLossMs = 10000;
  static constexpr int kLossMisses = 20;

  void delivered() {
    misses_ = 0;
    lost_ = false;
  }
  void failed(uint32_t now_ms) {
    if (misses_ == 0) first_miss_ms_ = now_ms;
    ++misses_;
    if (misses_ >= kLossMisses && now_ms - first_miss_ms_ >= kLossMs) lost_ = true;
  }
  bool lost() const { return lost_; }
  int misses() const { return misses_; }
  void reset() { delivered(); }

 private:
  int misses_ = 0;
  uint32_t first_miss_ms_ = 0;
  bool lost_ = false;
};

}  // namespace fs::espa
