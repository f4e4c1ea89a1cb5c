// TRY_UPLOAD: opens the OTA portal (hal/ota.h: upload, /log.csv, /status.json) for kWindowMs, keeps
// its status JSON fresh, then closes it (the adapter restores ESP-NOW). STOP cannot arrive while
// ESP-NOW is suspended; the window simply ends.
#pragma once

#include "context.h"
#include "job.h"

namespace fs::espa {

class OtaJob final : public Job {
 public:
  explicit OtaJob(Context& ctx) : ctx_(ctx) {}
  const char* name() const override { return "TRY_UPLOAD"; }
  LEDState led() const override { return LEDState::OTA_MODE; }
  void start(const CommandFrame& cmd, uint32_t now_ms) override;
  bool tick(uint32_t now_ms) override;
  void abort(uint32_t now_ms) override;

  static constexpr uint32_t kWindowMs = 5u * 60u * 1000u;
  static constexpr uint32_t kStatusPeriodMs = 1000;

 private:
  void publishStatus();

  Context& ctx_;
  bool open_ = false;
  uint32_t start_ms_ = 0;
  uint32_t next_status_ms_ = 0;
};

}  // namespace fs::espa
