// Announces a job the float runs (SIG job, protocol/signals.h): begin, then "running" once a second
// (a station that connects mid-job, or missed the begin frame, learns it within a second), then end.
#pragma once

#include <cstdint>

#include "context.h"

namespace fs::espa {

class JobAnnouncer {
 public:
  JobAnnouncer(Context& ctx, const char* job) : ctx_(ctx), job_(job) {}
  void begin(protocol::JobCause cause, float expect_s, uint32_t now_ms);
  void tick(uint32_t now_ms);
  void end(protocol::JobResult result);

 private:
  static constexpr uint32_t kRepeatMs = 1000;
  void send(float elapsed_s);
  Context& ctx_;
  const char* job_;
  protocol::JobCause cause_ = protocol::JobCause::Command;
  float expect_s_ = -1.0f;
  uint32_t began_ms_ = 0;
  uint32_t sent_ms_ = 0;
  bool active_ = false;
};

}  // namespace fs::espa
