#include "packets.h"

#include <cstdio>

#include "mission_log/record.h"

namespace fs::espa {

uint32_t sendPreDescent(Context& ctx, uint32_t mission_start_ms) {
  const DepthReading& d = ctx.depth.latest();
  mission_log::Record r;
  mission_log::setCompany(r, ctx.settings.company);
  r.profile_id = 0;
  r.time_s = static_cast<float>(ctx.now_ms - mission_start_ms) / 1000.0f;
  r.pressure_kpa = d.pressure_kpa;
  r.depth_m = d.top_m;
  r.depth_top_m = d.top_m;
  r.depth_bottom_m = d.bottom_m;
  mission_log::setPhase(r, "pre_descent");
  r.sensor_depth_m = d.sensor_m;
  r.syringe_u = ctx.motion.uActual();
  r.kind = mission_log::RecordKind::PreDescent;
  r.utc_ms = ctx.settings.utcMs(ctx.now_ms);
  ctx.log.append(r);

  char time_text[24];
  ctx.timeText(time_text, sizeof time_text);
  char json[kReplyTextLen];
  std::snprintf(
      json, sizeof json,
      "{\"type\":\"pre_descent\",\"company_number\":\"%s\",\"time\":\"%s\",\"utc_ms\":%llu,"
      "\"time_s\":%.2f,\"pressure_kpa\":%.2f,\"depth_m\":%.2f,\"ref\":\"top\",\"sensor_depth_m\":%.2f,"
      "\"mission\":%u,\"seq\":%lu}",
      r.company, time_text, static_cast<unsigned long long>(r.utc_ms), static_cast<double>(r.time_s),
      static_cast<double>(r.pressure_kpa), static_cast<double>(r.depth_m),
      static_cast<double>(r.sensor_depth_m), static_cast<unsigned>(ctx.log.mission()),
      static_cast<unsigned long>(r.seq));
  const uint32_t ticket = ctx.sendData(json, 1000);
  ctx.event("%s %s %.1f kpa %.2f meters", r.company, time_text, static_cast<double>(r.pressure_kpa),
            static_cast<double>(r.depth_m));
  return ticket;
}

void formatLivePacket(Context& ctx, const char* phase, char* out, unsigned cap) {
  const DepthReading& d = ctx.depth.latest();
  std::snprintf(out, cap,
                "{\"type\":\"live\",\"company_number\":\"%s\",\"time_s\":%.2f,\"pressure_kpa\":%.2f,"
                "\"depth_m\":%.2f,\"phase\":\"%s\",\"sensor_depth_m\":%.2f,\"depth_bottom_m\":%.2f,"
                "\"syringe_u\":%.4f,\"tof_mm\":%d,\"homed\":%s,\"depth_ok\":%s}",
                ctx.settings.company, static_cast<double>(ctx.now_ms) / 1000.0,
                static_cast<double>(d.pressure_kpa), static_cast<double>(d.top_m), phase,
                static_cast<double>(d.sensor_m), static_cast<double>(d.bottom_m),
                static_cast<double>(ctx.motion.uActual()), ctx.motion.lastTofMm(),
                ctx.motion.homed() ? "true" : "false", d.valid ? "true" : "false");
}

}  // namespace fs::espa
