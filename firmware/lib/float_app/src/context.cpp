#include "context.h"

#include <cstdio>
#include <cstring>

#include "config.h"
#include "control/failsafe.h"
#include "protocol/frames.h"
#include "protocol/safe_text.h"

namespace fs::espa {

Context::Context(const FloatHardware& h)
    : hw(h),
      hil_pressure(h.pressure, hil),
      hil_radio(h.radio, hil),
      link(hil_radio),
      depth(hil_pressure),
      motion(h.stepper, h.range),
      log(h.files, h.settings, config::FLASH_LOG_PATH),
      pid(control::defaultPidParams()),
      boot_state(h.settings),
      profile_store(h.settings) {
  applyFloatConfig();
  stored_profile = liveProfile();
  stored_hash = profileHash(stored_profile);
  refreshProfileHash();
}

namespace {
void applyImage(Context& ctx, const ProfileImage& img) {
  control::CascadeParams c = ctx.cascade.params();
  applyProfile(img, ctx.settings, c);
  char why[kReplyTextLen];
  ctx.cascade.setParams(c, why, sizeof why);  // checked with the image
  if (!ctx.selectController(ctx.settings.controller)) ctx.selectController("pid");
  ctx.applyFloatConfig();
}
}  // namespace

void Context::loadProfile() {
  char why[100] = "";
  ProfileImage img;
  const ProfileLoad got = profile_store.load(img, why, sizeof why);
  if (got == ProfileLoad::Stored) {
    applyImage(*this, img);
    stored_profile = img;
    std::snprintf(profile_source, sizeof profile_source, "stored");
  } else if (got == ProfileLoad::Refused) {
    // Never half applied: the defaults fly, the record stays until the team writes a new profile.
    stored_profile = defaultProfileImage();
    applyImage(*this, stored_profile);
    std::snprintf(profile_source, sizeof profile_source, "refused:%s", why);
    protocol::replaceControlChars(profile_source);
    event(
        "float profile refused: %s: flying the defaults (CONFIG_GET shows them; write a profile or "
        "CONFIG_RESET)",
        why);
  } else if (settings.loadLegacy(hw.settings)) {
    applyImage(*this, liveProfile());
    stored_profile = liveProfile();
    const bool saved = profile_store.save(stored_profile);
    std::snprintf(profile_source, sizeof profile_source, "migrated");
    event("float profile migrated from the old keys (profile, company, controller)%s",
          saved ? "" : ": NOT persisted");
  } else {
    stored_profile = liveProfile();
    std::snprintf(profile_source, sizeof profile_source, "defaults");
  }
  stored_hash = profileHash(stored_profile);
  refreshProfileHash();
}

bool Context::persistProfile(const char* set_by, const char* name) {
  const ProfileImage live = liveProfile();
  ProfileImage next = stored_profile;
  const size_t prefix = std::strlen(set_by);
  for (size_t i = 0; i < profile::kFieldCount; ++i) {
    const profile::Field& f = profile::kFields[i];
    const bool writer =
        std::strncmp(f.set_by, set_by, prefix) == 0 && (f.set_by[prefix] == '\0' || f.set_by[prefix] == '.');
    if (!writer || (name != nullptr && std::strcmp(f.name, name) != 0)) continue;
    const size_t at = profileFieldOffset(i);
    std::memcpy(next.bytes + at, live.bytes + at, profileFieldBytes(f.type));
  }
  char why[160];
  if (!checkProfileImage(next, why, sizeof why)) {
    // The stored fields and this one do not fit together (e.g. after an experiment): not stored.
    event("float profile not stored: %s", why);
    return false;
  }
  if (!profile_store.save(next)) return false;
  stored_profile = next;
  stored_hash = profileHash(next);
  std::snprintf(profile_source, sizeof profile_source, "stored");
  return true;
}

bool Context::resetProfile() {
  const ProfileImage d = defaultProfileImage();
  applyImage(*this, d);
  const bool saved = profile_store.save(d);
  stored_profile = d;
  stored_hash = profileHash(d);
  std::snprintf(profile_source, sizeof profile_source, saved ? "stored" : "defaults");
  refreshProfileHash();
  return saved;
}

void Context::refreshProfileHash() {
  profile_hash = profileHash(liveProfile());
}

void Context::applyFloatConfig() {
  const control::CascadeParams& p = cascade.params();
  depth.setGeometry({p.port_top_m, p.float_length_m - p.port_top_m, p.port_zero_m, p.water_kg_m3});
  motion.setMissionSpeed(
      static_cast<uint32_t>(static_cast<float>(config::MOTOR_MAX_STEPS) / p.stroke_s + 0.5f),
      static_cast<uint32_t>(p.accel_steps_s2 + 0.5f));
}

float Context::safeSinkU() const {
  return control::failsafeSinkU(cascade.params(), cascade.estimator());
}

bool Context::selectController(const char* name) {
  if (std::strcmp(name, "pid") == 0) {
    controller_ = &pid;
  } else if (std::strcmp(name, "cascade") == 0) {
    controller_ = &cascade;
  } else {
    return false;
  }
  if (name != settings.controller) std::snprintf(settings.controller, sizeof settings.controller, "%s", name);
  return true;
}

uint8_t Context::flags() const {
  uint8_t f = 0;
  if (settings.auto_mode) f |= kFlagAutoMode;
  if (log.hasUnsentData()) f |= kFlagHasData;
  if (executing) f |= kFlagExecuting;
  if (hil.active()) f |= kFlagSimulated;
  return f;
}

ReplyFrame Context::frame(ReplyKind kind, uint16_t seq, const char* text) const {
  return protocol::makeReply(kind, seq, battery_mv, flags(), text);
}

uint32_t Context::sendData(const char* text, uint32_t retry_window_ms) {
  return link.send(frame(ReplyKind::Data, 0, text), retry_window_ms, false);
}

void Context::consoleLine(const char* text) {
  hw.console.write(text, std::strlen(text));
  hw.console.write("\r\n", 2);
}

void Context::signal(const char* text) {
  consoleLine(text);
  link.send(frame(ReplyKind::Signal, 0, text), 0, false);  // dropped when the queue is full
}

void Context::vlog(bool radio, const char* fmt, va_list args) {
  char text[kReplyTextLen];
  std::vsnprintf(text, sizeof text, fmt, args);
  protocol::replaceControlChars(text);  // events echo received text: keep each one a single line
  char line[kReplyTextLen + 4];
  std::snprintf(line, sizeof line, "# %s", text);
  consoleLine(line);
  if (radio) link.send(frame(ReplyKind::Log, 0, text), 0, false);  // dropped when the queue is full
}

void Context::event(const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  vlog(true, fmt, args);
  va_end(args);
}

void Context::bench(bool forward, const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  vlog(forward || settings.debug, fmt, args);
  va_end(args);
}

void Context::timeText(char* out, unsigned cap) const {
  const uint64_t utc = settings.utcMs(now_ms);
  if (utc != 0) {
    const uint64_t s = (utc / 1000) % 86400;
    std::snprintf(out, cap, "%u:%02u:%02u UTC", static_cast<unsigned>(s / 3600),
                  static_cast<unsigned>(s / 60 % 60), static_cast<unsigned>(s % 60));
  } else {
    const uint32_t s = now_ms / 1000;
    std::snprintf(out, cap, "%u:%02u:%02u FLOAT", static_cast<unsigned>(s / 3600),
                  static_cast<unsigned>(s / 60 % 60), static_cast<unsigned>(s % 60));
  }
}

}  // namespace fs::espa
