#include "instant_commands.h"

#include <cstdio>
#include <cstring>

#include "config.h"
#include "instant_json.h"
#include "mission_job.h"
#include "packets.h"
#include "preconditions.h"

namespace fs::espa {

void InstantCommands::apply(const CommandSpec& spec, const CommandFrame& f) {
  using Handler = void (InstantCommands::*)(const CommandFrame&);
  struct Entry {
    Cmd number;
    Handler handler;
  };
#define FS_INSTANT_ENTRY(Name) {Cmd::Name, &InstantCommands::on##Name},
  static constexpr Entry kHandlers[] = {FS_INSTANT_COMMANDS(FS_INSTANT_ENTRY)};
#undef FS_INSTANT_ENTRY
  for (const Entry& e : kHandlers) {
    if (e.number == spec.number) {
      (this->*e.handler)(f);
      ctx_.refreshProfileHash();  // the heartbeat carries the hash of what now flies
      return;
    }
  }
}

void InstantCommands::onClearSd(const CommandFrame&) {
  ctx_.log.clear();
  auto_.mission_done = false;
  ctx_.event("CLEAR_SD: flash log %s cleared (this firmware has no legacy EEPROM buffer)", ctx_.log.path());
}

void InstantCommands::onSwitchAutoMode(const CommandFrame&) {
  ctx_.settings.auto_mode = !ctx_.settings.auto_mode;
  if (ctx_.settings.auto_mode) auto_.mission_done = false;
  auto_.link_watch.reset();
  ctx_.event("Auto Mode %s (a mission starts after %lu s without link, at most %d profiles)",
             ctx_.settings.auto_mode ? "on" : "off", static_cast<unsigned long>(LinkWatch::kLossMs / 1000),
             MissionJob::kAutoMaxProfiles);
}

void InstantCommands::onSendPackage(const CommandFrame&) {
  char json[kReplyTextLen];
  formatLivePacket(ctx_, "live", json, sizeof json);
  ctx_.sendData(json, 300);
}

void InstantCommands::onParams(const CommandFrame& f) {
  const args::Params a = args::Params::of(f);
  ctx_.pid.setGains(a.kp, a.ki, a.kd);
  ctx_.event("PID gains kp=%.4f ki=%.4f kd=%.4f", static_cast<double>(a.kp), static_cast<double>(a.ki),
             static_cast<double>(a.kd));
}

void InstantCommands::onTestFreq(const CommandFrame& f) {
  const uint32_t asked = args::TestFreq::of(f).freq;
  uint32_t hz = asked < config::TEST_FREQ_MIN ? config::TEST_FREQ_MIN : asked;
  if (hz > config::TEST_FREQ_MAX) hz = config::TEST_FREQ_MAX;
  ctx_.settings.test_freq_hz = static_cast<uint16_t>(hz);
  if (hz != asked) {
    ctx_.event("TEST_FREQ %lu clamped to %lu steps/s (valid %lu..%lu)", static_cast<unsigned long>(asked),
               static_cast<unsigned long>(hz), static_cast<unsigned long>(config::TEST_FREQ_MIN),
               static_cast<unsigned long>(config::TEST_FREQ_MAX));
  } else {
    ctx_.event("TEST_FREQ %lu steps/s", static_cast<unsigned long>(hz));
  }
}

void InstantCommands::onDebug(const CommandFrame&) {
  ctx_.settings.debug = !ctx_.settings.debug;
  ctx_.event("debug forwarding %s", ctx_.settings.debug ? "on" : "off");
}

void InstantCommands::onParamsExt(const CommandFrame& f) {
  const args::ParamsExt a = args::ParamsExt::of(f);
  ctx_.pid.setExt(static_cast<uint16_t>(a.period_ms + 0.5f), a.alpha_d);
  ctx_.event("PID period %u ms, alpha_d %.3f", static_cast<unsigned>(ctx_.pid.params().period_ms),
             static_cast<double>(a.alpha_d));
}

void InstantCommands::onSurfaceOffset(const CommandFrame& f) {
  ctx_.settings.surface_offset_m = args::SurfaceOffset::of(f).m;
  const bool saved = ctx_.persistProfile("SURFACE_OFFSET");
  ctx_.event("Surface target offset set to %.3f m%s", static_cast<double>(ctx_.settings.surface_offset_m),
             saved ? " (saved)" : " (NOT persisted)");
}

void InstantCommands::onProfileSet(const CommandFrame& f) {
  ctx_.settings.profile = profileFrom(f);
  const bool saved = ctx_.persistProfile("PROFILE_SET");
  const MissionProfile& p = ctx_.settings.profile;
  ctx_.event(
      "Profile config %s: %ld profile(s), deep %.3f m bottom, shallow %.3f m top, tol %.3f, hold %.1f s, "
      "timeouts %.0f/%.0f s",
      saved ? "saved" : "set (NOT persisted)", static_cast<long>(p.count),
      static_cast<double>(p.deep_bottom_m), static_cast<double>(p.shallow_top_m),
      static_cast<double>(p.tolerance_m), static_cast<double>(p.hold_s),
      static_cast<double>(p.descent_timeout_s), static_cast<double>(p.ascent_timeout_s));
}

void InstantCommands::onProfileGet(const CommandFrame&) {
  char json[320];  // ~230 characters in practice; the frame holds 239
  formatProfilePacket(ctx_, json, sizeof json);
  ctx_.sendData(json, 300);
}

void InstantCommands::onTimeSync(const CommandFrame& f) {
  const uint64_t unix_ms = args::TimeSync::of(f).unix_ms;
  ctx_.settings.time_synced = true;
  ctx_.settings.sync_unix_ms = unix_ms;
  ctx_.settings.sync_local_ms = ctx_.now_ms;
  char t[24];
  ctx_.timeText(t, sizeof t);
  ctx_.event("TIME_SYNC: %s (unix_ms %llu)", t, static_cast<unsigned long long>(unix_ms));
}

void InstantCommands::onCompanySet(const CommandFrame& f) {
  const args::CompanySet a = args::CompanySet::of(f);
  static_assert(sizeof a.company <= sizeof ctx_.settings.company, "the settings hold any valid company");
  std::memcpy(ctx_.settings.company, a.company, sizeof a.company);
  const bool saved = ctx_.persistProfile("COMPANY_SET");
  ctx_.event("company number %s%s", ctx_.settings.company, saved ? " (saved)" : " (NOT persisted)");
}

void InstantCommands::onControllerSet(const CommandFrame& f) {
  ctx_.selectController(args::ControllerSet::of(f).name);
  const bool saved = ctx_.persistProfile("CONTROLLER_SET");
  ctx_.event("depth controller %s%s", ctx_.controller().name(), saved ? " (saved)" : " (NOT persisted)");
}

void InstantCommands::onCascadeSet(const CommandFrame& f) {
  const args::CascadeSet a = args::CascadeSet::of(f);
  char why[kReplyTextLen];
  if (!ctx_.cascade.setParam(a.name, a.value, why, sizeof why)) {
    ctx_.event("CASCADE_SET %s not applied: %s", a.name, why);  // validated before the ACK
    return;
  }
  ctx_.applyFloatConfig();
  const bool saved = ctx_.persistProfile("CASCADE_SET", a.name);
  ctx_.event("cascade %s=%.6g%s", a.name, static_cast<double>(a.value),
             saved ? " (saved)" : " (NOT persisted)");
}

void InstantCommands::onCascadeTry(const CommandFrame& f) {
  const args::CascadeTry a = args::CascadeTry::of(f);
  char why[kReplyTextLen];
  if (!ctx_.cascade.setParam(a.name, a.value, why, sizeof why)) {
    ctx_.event("CASCADE_TRY %s not applied: %s", a.name, why);
    return;
  }
  ctx_.applyFloatConfig();
  ctx_.event("cascade %s=%.6g (a try: RAM only, lost at reboot; CASCADE_SET stores it)", a.name,
             static_cast<double>(a.value));
}

void InstantCommands::onConfigGet(const CommandFrame&) {
  sendFloatProfile(ctx_);
}

void InstantCommands::onConfigSet(const CommandFrame& f) {
  const args::ConfigSet a = args::ConfigSet::of(f);
  const int field = findProfileField(a.name);  // checked before the ACK (profile_field)
  if (field < 0) return;
  ProfileImage live = ctx_.liveProfile();
  if (profile::kFields[field].type == profile::FieldType::I32) {
    live.setI32(static_cast<size_t>(field), static_cast<int32_t>(a.value));
  } else {
    live.setF32(static_cast<size_t>(field), a.value);
  }
  control::CascadeParams c = ctx_.cascade.params();
  applyProfile(live, ctx_.settings, c);
  char why[kReplyTextLen];
  ctx_.cascade.setParams(c, why, sizeof why);
  ctx_.applyFloatConfig();
  const bool saved = ctx_.persistProfile(profile::kFields[field].set_by, a.name);
  ctx_.event("profile %s=%.9g%s", a.name, static_cast<double>(a.value),
             saved ? " (saved)" : " (NOT persisted)");
}

void InstantCommands::onConfigReset(const CommandFrame&) {
  const bool saved = ctx_.resetProfile();
  ctx_.event("float profile reset to the factory defaults%s", saved ? " (saved)" : " (NOT persisted)");
}

void InstantCommands::onCascadeGet(const CommandFrame&) {
  sendCascadeParams(ctx_);
}

}  // namespace fs::espa
