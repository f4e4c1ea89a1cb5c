#include "ota_job.h"

#include "packets.h"

namespace fs::espa {

void OtaJob::publishStatus() {
  char json[kReplyTextLen];
  formatLivePacket(ctx_, "ota", json, sizeof json);
  ctx_.hw.ota->setStatusJson(json);
}

void OtaJob::start(const CommandFrame&, uint32_t now_ms) {
  start_ms_ = now_ms;
  next_status_ms_ = now_ms;
  ctx_.motion.stop();
  open_ = ctx_.hw.ota != nullptr && ctx_.hw.ota->open(ctx_.log.path());
  if (!open_) {
    ctx_.event("TRY_UPLOAD: the access point could not start; ESP-NOW kept");
    return;
  }
  ctx_.consoleLine("# TRY_UPLOAD: portal open for 300 s (firmware upload, /log.csv, /status.json)");
  publishStatus();
}

bool OtaJob::tick(uint32_t now_ms) {
  if (!open_) return true;
  ctx_.hw.ota->poll();
  if (static_cast<int32_t>(now_ms - next_status_ms_) >= 0) {
    next_status_ms_ = now_ms + kStatusPeriodMs;
    publishStatus();
  }
  if (now_ms - start_ms_ >= kWindowMs) {
    ctx_.hw.ota->close();
    open_ = false;
    ctx_.event("TRY_UPLOAD: portal closed after 300 s; ESP-NOW restored");
    return true;
  }
  return false;
}

void OtaJob::abort(uint32_t) {
  if (open_ && ctx_.hw.ota != nullptr) ctx_.hw.ota->close();
  open_ = false;
}

}  // namespace fs::espa
