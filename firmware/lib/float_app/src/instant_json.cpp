#include "instant_json.h"

#include <cstdio>
#include <cstring>
#include <initializer_list>

#include "config.h"
#include "protocol/safe_text.h"

namespace fs::espa {

void formatProfilePacket(const Context& ctx, char* out, size_t cap) {
  const MissionProfile& p = ctx.settings.profile;
  char company[2 * sizeof ctx.settings.company];  // validated on set and load; escaped anyway
  protocol::jsonEscape(ctx.settings.company, company, sizeof company);
  // A 15-character company with the widest values needs 242: then float_length_m (the profile's,
  // CONFIG_GET has it too) is left out rather than the packet cut (which would not be JSON).
  for (const bool with_length : {true, false}) {
    char length[32] = "";
    if (with_length)
      std::snprintf(length, sizeof length, ",\"float_length_m\":%.3f",
                    static_cast<double>(ctx.cascade.params().float_length_m));
    const int n = std::snprintf(
        out, cap,
        "{\"type\":\"profile\",\"count\":%ld,\"deep_bottom_m\":%.3f,\"shallow_top_m\":%.3f,"
        "\"tolerance_m\":%.3f,\"hold_s\":%.1f,\"descent_timeout_s\":%.1f,\"ascent_timeout_s\":%.1f,"
        "\"surface_offset_m\":%.3f,\"company_number\":\"%s\"%s}",
        static_cast<long>(p.count), static_cast<double>(p.deep_bottom_m),
        static_cast<double>(p.shallow_top_m), static_cast<double>(p.tolerance_m),
        static_cast<double>(p.hold_s), static_cast<double>(p.descent_timeout_s),
        static_cast<double>(p.ascent_timeout_s), static_cast<double>(ctx.settings.surface_offset_m), company,
        length);
    if (n > 0 && static_cast<size_t>(n) < kReplyTextLen) break;
  }
}

void sendCascadeParams(Context& ctx) {
  std::size_t count = 0;
  const control::CascadeParamSpec* specs = control::cascadeParamSpecs(count);
  const control::CascadeParams& now = ctx.cascade.params();
  char json[kReplyTextLen];
  int part = 0;
  std::size_t i = 0;
  while (i < count) {
    int n = std::snprintf(json, sizeof json, "{\"type\":\"cascade_params\",\"part\":%d,\"params\":{", ++part);
    bool first = true;
    while (i < count) {
      char entry[96];
      const int m = std::snprintf(entry, sizeof entry, "%s\"%s\":[%.6g,%.6g,%.6g]", first ? "" : ",",
                                  specs[i].name, static_cast<double>(now.*(specs[i].field)),
                                  static_cast<double>(specs[i].min), static_cast<double>(specs[i].max));
      if (n + m + 3 > static_cast<int>(sizeof json) - 1) break;  // "}}" and the NUL must fit
      std::memcpy(json + n, entry, static_cast<std::size_t>(m) + 1);
      n += m;
      first = false;
      ++i;
    }
    std::snprintf(json + n, sizeof json - static_cast<std::size_t>(n), "}}");
    ctx.sendData(json, 2000);
  }
}

void sendFloatProfile(Context& ctx) {
  const ProfileImage live = ctx.liveProfile();
  char json[kReplyTextLen];
  int part = 0;
  size_t i = 0;
  while (i < profile::kFieldCount) {
    int n = std::snprintf(json, sizeof json, "{\"type\":\"float_profile\",\"part\":%d,\"fields\":{", ++part);
    bool first = true;
    while (i < profile::kFieldCount) {
      char value[48];
      jsonValue(live, i, value, sizeof value);
      char entry[96];
      const int m = std::snprintf(entry, sizeof entry, "%s\"%s\":%s", first ? "" : ",",
                                  profile::kFields[i].name, value);
      if (n + m + 3 > static_cast<int>(sizeof json) - 1) break;  // "}}" and the NUL must fit
      std::memcpy(json + n, entry, static_cast<size_t>(m) + 1);
      n += m;
      first = false;
      ++i;
    }
    std::snprintf(json + n, sizeof json - static_cast<size_t>(n), "}}");
    ctx.sendData(json, 2000);
  }
  char source[2 * sizeof ctx.profile_source];
  protocol::jsonEscape(ctx.profile_source, source, sizeof source);
  std::snprintf(json, sizeof json,
                "{\"type\":\"float_profile_end\",\"version\":%u,\"fields\":%u,\"hash\":\"%08lx\",\"source\":"
                "\"%.96s\",\"experiment\":%s}",
                static_cast<unsigned>(profile::kVersion), static_cast<unsigned>(profile::kFieldCount),
                static_cast<unsigned long>(ctx.profile_hash), source,
                ctx.profile_hash != ctx.stored_hash ? "true" : "false");
  ctx.sendData(json, 2000);
}

}  // namespace fs::espa
