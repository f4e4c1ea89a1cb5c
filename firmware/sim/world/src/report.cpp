// The headless run's JSON report and ground-truth CSV.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "config.h"
#include "sim/mission_run.h"

namespace fs::sim {

namespace {

using nlohmann::json;

double round6(double v) {
  return std::round(v * 1e6) / 1e6;
}

json contactJson(const ContactEvent& c) {
  return {{"surface", c.surface == ContactSurface::Ice ? "ice" : "floor"},
          {"t_s", round6(c.start_s)},
          {"duration_s", c.end_s >= 0.0 ? json(round6(c.end_s - c.start_s)) : json(nullptr)},
          {"max_force_n", round6(c.max_force_n)},
          {"max_penetration_m", round6(c.max_penetration_m)},
          {"impact_speed_m_s", round6(c.impact_speed_m_s)},
          {"touches", c.touches}};
}

json faultJson(const FaultRecord& f) {
  json j = {{"kind", faultName(f.fault.kind)},
            {"at_s", f.fault.at_s},
            {"duration_s", f.fault.duration_s},
            {"value", f.fault.value},
            {"applied", f.started_s >= 0.0},
            {"started_s", f.started_s >= 0.0 ? json(round6(f.started_s)) : json(nullptr)},
            {"ended_s", f.ended_s >= 0.0 ? json(round6(f.ended_s)) : json(nullptr)}};
  switch (f.fault.kind) {
    case FaultKind::LinkDrop:
      j["observed"] = {{"attempts_lost", f.count}};
      break;
    case FaultKind::SerialClose:
      j["observed"] = {{"bytes_dropped", f.count}};
      break;
    case FaultKind::EspaReset:
      j["observed"] = {{"espa_boots", f.count}};
      break;
    case FaultKind::PressureStick:
      j["observed"] = {{"frozen_reads", f.count}};
      break;
    case FaultKind::LoseSteps:
      j["observed"] = {{"steps_lost", f.count}};
      break;
    case FaultKind::BatterySag:
      j["observed"] = {
          {"min_read_mv", f.started_s >= 0.0 && f.value < 65535.0 ? json(f.value) : json(nullptr)}};
      break;
    case FaultKind::PressureInvalid:
    case FaultKind::TofDropout:
      j["observed"] = {{"failed_reads", f.count}};
      break;
    case FaultKind::ProfilePowerCut:
      j["observed"] = {{"power_cuts", f.count}};
      break;
    case FaultKind::Retrieve:
      j["observed"] = json::object();
      break;
  }
  return j;
}

json linkJson(const LinkStats& s) {
  return {{"espa_sent", s.sent[0]},
          {"espa_delivered", s.delivered[0]},
          {"espa_acked", s.acked[0]},
          {"espa_failed", s.failed[0]},
          {"espb_sent", s.sent[1]},
          {"espb_delivered", s.delivered[1]},
          {"espb_acked", s.acked[1]},
          {"espb_failed", s.failed[1]},
          {"refused", s.refused[0] + s.refused[1]},
          {"attempts_blocked_underwater", s.attempts_blocked_underwater},
          {"attempts_lost_random", s.attempts_lost_random},
          {"attempts_lost_burst", s.attempts_lost_burst},
          {"attempts_lost_fault", s.attempts_lost_fault},
          {"rx_overflow", s.rx_overflow},
          {"bursts", s.bursts}};
}

}  // namespace

std::string reportJson(const MissionResult& r, bool timing) {
  json j;
  j["mission_time_s"] = r.mission_time_s >= 0.0 ? json(round6(r.mission_time_s)) : json(nullptr);
  json req = json::object();
  for (const RequirementResult& q : r.requirements) req[q.name] = {{"pass", q.pass}, {"detail", q.detail}};
  j["verdict"] = {{"pass", r.pass}, {"requirements", req}};
  json holds = json::array();
  for (const HoldResult& h : r.holds)
    holds.push_back({{"profile", h.profile},
                     {"kind", h.kind},
                     {"reference", h.kind == "deep" ? "bottom" : "top"},
                     {"target_m", h.target_m},
                     {"start_s", round6(h.start_s)},
                     {"end_s", round6(h.end_s)},
                     {"mean_err_m", round6(h.mean_err_m)},
                     {"rms_err_m", round6(h.rms_err_m)},
                     {"max_err_m", round6(h.max_err_m)},
                     {"samples", h.samples}});
  j["truth_holds"] = holds;
  json packet_holds = json::array();
  for (const PacketHold& h : r.packet_holds)
    packet_holds.push_back(
        {{"profile", h.profile},
         {"kind", h.deep ? "deep" : "shallow"},
         {"reference", h.deep ? "bottom" : "top"},
         {"target_m", h.deep ? config::DEEP_TARGET_BOTTOM_M : config::SHALLOW_TARGET_TOP_M},
         {"pass", h.pass},
         {"failed", h.failed.empty() ? json(nullptr) : json(h.failed)},
         {"packets", h.packets},
         {"start_s", round6(h.first_s)},
         {"end_s", round6(h.last_s)},
         {"mean_err_m", round6(h.mean_m)},
         {"rms_err_m", round6(h.rms_m)},
         {"max_err_m", round6(h.max_m)},
         {"depth_bias_m", round6(h.bias_m)},
         {"samples", h.samples}});
  j["holds"] = packet_holds;
  j["hold_mission_time_s"] =
      r.hold_mission_time_s >= 0.0 ? json(round6(r.hold_mission_time_s)) : json(nullptr);
  j["depth_bias_m"] = round6(r.depth_bias_m);
  j["surface_breaches"] = r.surface_breaches;
  j["judged_ice_contacts"] = r.ice_contacts;
  json ice = json::array(), floor = json::array();
  for (const ContactEvent& c : r.contacts)
    (c.surface == ContactSurface::Ice ? ice : floor).push_back(contactJson(c));
  j["ice_contacts"] = ice;
  j["floor_contacts"] = floor;
  j["packets"] = {{"live", r.packets.live},
                  {"downloaded", r.packets.downloaded},
                  {"judge", r.packets.judge},
                  {"duplicates", r.packets.duplicates},
                  {"flash_rows", r.packets.flash_rows},
                  {"flash_replayable", r.packets.flash_replayable},
                  {"torn_rows", r.packets.torn_rows},
                  {"pre_descent", r.packets.pre_descent},
                  {"stop_data", r.packets.stop_data},
                  {"link", linkJson(r.link)}};
  json profiles = json::array();
  for (const ProfileResult& p : r.profiles)
    profiles.push_back({{"profile", p.profile},
                        {"start_s", round6(p.start_s)},
                        {"end_s", p.end_s >= 0.0 ? json(round6(p.end_s)) : json(nullptr)},
                        {"deep_hold", p.deep_hold},
                        {"shallow_hold", p.shallow_hold},
                        {"surface_breach", p.surface_breach},
                        {"min_top_m", round6(p.min_top_m)}});
  j["profiles"] = profiles;
  json faults = json::array();
  for (const FaultRecord& f : r.faults) faults.push_back(faultJson(f));
  j["faults"] = faults;
  double worst = 0.0;
  for (const ReportedRecord& rec : r.reported)
    worst = std::max(worst, std::fabs(rec.depth_m - rec.true_depth_m));
  j["reported_vs_truth"] = {{"records", r.reported.size()}, {"max_abs_depth_err_m", round6(worst)}};
  j["events"] = {
      {"go_accepted_s", r.go_accepted_s >= 0.0 ? json(round6(r.go_accepted_s)) : json(nullptr)},
      {"mission_start_s", r.mission_start_s >= 0.0 ? json(round6(r.mission_start_s)) : json(nullptr)},
      {"back_with_data_s", r.back_with_data_s >= 0.0 ? json(round6(r.back_with_data_s)) : json(nullptr)},
      {"download_done_s", r.download_done_s >= 0.0 ? json(round6(r.download_done_s)) : json(nullptr)},
      {"setup", r.setup_replies},
      {"espa_boots", r.espa_boots},
      {"final_step_error", r.final_step_error},
      {"missed_steps", r.missed_steps},
      {"blocked_steps", r.blocked_steps},
      {"gave_up", r.gave_up.empty() ? json(nullptr) : json(r.gave_up)}};
  j["sim_time_s"] = round6(r.sim_time_s);
  j["seed"] = r.seed;
  j["scenario"] = json::parse(r.scenario_json);
  if (timing) {
    j["timing"] = {{"wall_time_s", r.wall_time_s},
                   {"speed_factor", r.wall_time_s > 0.0 ? r.sim_time_s / r.wall_time_s : 0.0}};
  }
  return j.dump();
}

bool writeTruthCsv(const MissionResult& r, const std::string& path, std::string& error) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    error = "cannot write " + path;
    return false;
  }
  std::fputs(
      "t_s,true_top_m,true_bottom_m,true_velocity_m_s,true_u,true_pressure_mbar,true_tof_mm,true_battery_v,"
      "ice_force_n,floor_force_n,link_up,believed_u,read_pressure_mbar,read_battery_mv,reported_time_s,"
      "reported_depth_m,reported_ref,reported_phase,reported_kind,reported_profile\n",
      f);
  size_t next = 0;
  for (size_t i = 0; i < r.trace.size(); ++i) {
    const TruthSample& s = r.trace[i];
    std::fprintf(f, "%.3f,%.5f,%.5f,%.5f,%.5f,%.3f,%.2f,%.4f,%.4f,%.4f,%d,%.5f,%.2f,%u", s.t_s, s.top_m,
                 s.bottom_m, s.velocity_m_s, s.u_true, s.pressure_mbar, s.tof_mm, s.battery_v, s.ice_force_n,
                 s.floor_force_n, s.link_up ? 1 : 0, s.u_believed, static_cast<double>(s.pressure_read_mbar),
                 static_cast<unsigned>(s.battery_read_mv));
    const double half = i + 1 < r.trace.size() ? (r.trace[i + 1].t_s - s.t_s) / 2.0 : 1e9;
    // Records are in time order; attach each to the truth row nearest its time.
    bool wrote = false;
    while (next < r.reported.size() && r.reported[next].sim_t_s < s.t_s + half) {
      const ReportedRecord& rec = r.reported[next++];
      if (wrote) continue;  // more than one record per row (rare): keep the first
      std::fprintf(f, ",%.2f,%.3f,%s,%s,%s,%d", rec.time_s, rec.depth_m, rec.ref.c_str(), rec.phase.c_str(),
                   rec.kind.c_str(), rec.profile_id);
      wrote = true;
    }
    if (!wrote) std::fputs(",,,,,,", f);
    std::fputc('\n', f);
  }
  const bool ok = std::fclose(f) == 0;
  if (!ok) error = "error writing " + path;
  return ok;
}

}  // namespace fs::sim
