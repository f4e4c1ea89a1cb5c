#include "job_announcer.h"

namespace fs::espa {

void JobAnnouncer::begin(protocol::JobCause cause, float expect_s, uint32_t now_ms) {
  cause_ = cause;
  expect_s_ = expect_s;
  began_ms_ = sent_ms_ = now_ms;
  active_ = true;
  send(-1.0f);
}

void JobAnnouncer::tick(uint32_t now_ms) {
  if (!active_ || now_ms - sent_ms_ < kRepeatMs) return;
  sent_ms_ = now_ms;
  send(static_cast<float>(now_ms - began_ms_) / 1000.0f);
}

void JobAnnouncer::end(protocol::JobResult result) {
  if (!active_) return;
  active_ = false;
  char text[protocol::kSignalLen];
  protocol::formatJobEnd(text, sizeof text, job_, result);
  ctx_.signal(text);
}

void JobAnnouncer::send(float elapsed_s) {
  char text[protocol::kSignalLen];
  protocol::formatJobBegin(text, sizeof text, job_, cause_, elapsed_s, expect_s_);
  ctx_.signal(text);
}

}  // namespace fs::espa
