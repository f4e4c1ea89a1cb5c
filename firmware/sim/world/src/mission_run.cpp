#include "sim/mission_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "config.h"

namespace fs::sim {

namespace {

namespace fsys = std::filesystem;
using nlohmann::json;

std::string makeTempDir() {
  std::string tmpl = (fsys::temp_directory_path() / "float-sim-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) return "";
  return tmpl;
}

struct FlashRows {
  int rows = 0;
  int replayable = 0;
  int torn = 0;
};

FlashRows countFlashRows(const std::string& data_dir) {
  DirFileStore files((fsys::path(data_dir) / "flash").string());
  std::string text;
  char buf[4096];
  for (size_t off = 0;;) {
    const size_t n = files.read(config::FLASH_LOG_PATH, off, buf, sizeof buf);
    if (n == 0) break;
    text.append(buf, n);
    off += n;
  }
  FlashRows out;
  size_t start = 0;
  for (size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1) {
    const std::string line = text.substr(start, nl - start);
    if (line.empty() || line.rfind("company_number", 0) == 0) continue;
    ++out.rows;
    if (line.find("~torn") != std::string::npos) {  // sealed by MissionLog::begin after a torn write
      ++out.torn;
      continue;
    }
    size_t field = 0, at = 0;  // the kind is the 11th column
    while (field < 10 && (at = line.find(',', at)) != std::string::npos) {
      ++at;
      ++field;
    }
    if (field == 10 && line.compare(at, 7, "sample,") != 0) ++out.replayable;
  }
  return out;
}

double truthAt(const std::vector<TruthSample>& trace, double t_s, bool bottom) {
  if (trace.empty()) return 0.0;
  auto it = std::lower_bound(trace.begin(), trace.end(), t_s,
                             [](const TruthSample& s, double t) { return s.t_s < t; });
  if (it == trace.end()) --it;
  return bottom ? it->bottom_m : it->top_m;
}

void collectPackets(const VirtualStation& station, MissionResult& r) {
  r.packets.live = static_cast<int>(station.livePackets().size());
  r.packets.pre_descent = !station.preDescentPacket().empty();
  r.packets.stop_data = station.stopDataSeen();
  r.mission_start_s = r.go_accepted_s;
  if (r.packets.pre_descent) {
    const json pre = json::parse(station.preDescentPacket(), nullptr, false);
    if (pre.is_object() && pre.contains("time_s") && pre["time_s"].is_number())
      r.mission_start_s = station.preDescentRxS() - pre["time_s"].get<double>();
  }
  std::map<uint64_t, bool> seen;
  for (const std::string& text : station.downloaded()) {
    const json j = json::parse(text, nullptr, false);
    if (!j.is_object()) continue;
    const uint64_t seq = j.value("seq", uint64_t{0});
    if (seen.count(seq)) {
      ++r.packets.duplicates;
      continue;
    }
    seen[seq] = true;
    ReportedRecord rec;
    rec.profile_id = j.value("profile_id", 0);
    rec.time_s = j.value("time_s", 0.0);
    rec.depth_m = j.value("depth_m", 0.0);
    rec.ref = j.value("ref", std::string("top"));
    const auto figure = [&j](const char* key) {
      return j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::nan("");
    };
    rec.top_m = figure("depth_top_m");
    rec.bottom_m = figure("depth_bottom_m");
    rec.phase = j.value("phase", std::string());
    rec.kind = j.value("kind", std::string());
    rec.sim_t_s = r.mission_start_s + rec.time_s;
    rec.true_depth_m = truthAt(r.trace, rec.sim_t_s, rec.ref == "bottom");
    r.reported.push_back(rec);
    if (rec.kind == "judge") ++r.packets.judge;
  }
  std::stable_sort(r.reported.begin(), r.reported.end(),
                   [](const ReportedRecord& a, const ReportedRecord& b) { return a.sim_t_s < b.sim_t_s; });
  r.packets.downloaded = static_cast<int>(r.reported.size());
}

const char* checkText(const std::string& failed) {
  if (failed == "no_packets") return "fewer than 7 judge packets of the hold downloaded";
  if (failed == "spacing") return "judge packets not 5 s apart";
  if (failed == "reported_out_of_band") return "a reported depth outside the band";
  if (failed == "true_out_of_band_at_packet") return "the true depth outside the band at a packet";
  if (failed == "true_out_of_band_between_packets") return "the true depth left the band between packets";
  return "ok";
}

void judgeRequirements(MissionResult& r, const JudgeRules& rules, double ice_cleared_s) {
  auto add = [&](std::string name, bool pass, std::string detail) {
    r.requirements.push_back({std::move(name), pass, std::move(detail)});
  };
  // The first dive: the top passes dive_start_top_m after GO (the truth judge's profile 1 start).
  double dive_s = -1.0;
  if (!r.profiles.empty()) dive_s = r.profiles.front().start_s;
  const double recovery_s = ice_cleared_s >= 0.0 ? ice_cleared_s : r.sim_time_s;
  int complete = 0;
  double profile_start = dive_s;
  double bias_sum = 0.0;
  int bias_n = 0;
  for (int k = 1; k <= rules.profiles; ++k) {
    const std::string pre = "profile" + std::to_string(k) + "_";
    bool both = true;
    double end = -1.0;
    double after_s = -1e300;  // the shallow hold is looked for after the deep one (when found)
    for (const bool deep : {true, false}) {
      PacketHold h = judgeHoldPackets(r.reported, r.trace, k, deep, rules, after_s);
      const bool reported_ok =
          h.failed != "no_packets" && h.failed != "spacing" && h.failed != "reported_out_of_band";
      if (deep && reported_ok) after_s = h.last_s;
      char detail[240];
      std::snprintf(detail, sizeof detail,
                    "%s: 7 judge packets 5 s apart, %s %.2f +- %.2f m on reported and true depth: %s%s",
                    deep ? "deep" : "shallow", deep ? "bottom" : "top",
                    deep ? rules.deep_target_bottom_m : rules.shallow_target_top_m, rules.tolerance_m,
                    h.pass ? "pass" : "FAIL, ", h.pass ? "" : checkText(h.failed));
      add(pre + (deep ? "deep_hold" : "shallow_hold"), h.pass, detail);
      add(pre + (deep ? "records_show_deep_hold" : "records_show_shallow_hold"), reported_ok,
          reported_ok ? "7 downloaded judge packets 5 s apart in band (reported depth)"
                      : checkText(h.failed));
      if (h.pass) {
        bias_sum += h.bias_m * h.packets;
        bias_n += h.packets;
      }
      both = both && h.pass;
      if (!deep && h.pass) end = h.last_s;
      r.packet_holds.push_back(h);
    }
    if (both) ++complete;
    // Ice and surface count from the first dive until recovery: for a profile whose last hold is
    // judged, until its last packet; otherwise until the sheet is lifted (back with data).
    const double from = profile_start;
    const double to = end >= 0.0 ? end : recovery_s;
    int ice = 0, breaches = 0;
    double min_top = 1e9;
    if (from >= 0.0) {
      for (const ContactEvent& c : r.contacts)
        if (c.surface == ContactSurface::Ice && c.start_s >= from && c.start_s <= to) ++ice;
      bool above = false;
      for (const TruthSample& s : r.trace) {
        if (s.t_s < from || s.t_s > to) continue;
        min_top = std::min(min_top, s.top_m);
        const bool now = s.top_m <= 0.0;
        if (now && !above) ++breaches;
        above = now;
      }
    }
    r.ice_contacts += ice;
    r.surface_breaches += breaches;
    char detail[160];
    std::snprintf(detail, sizeof detail, "%d ice contacts, %d surface breaches, shallowest top %.3f m", ice,
                  breaches, min_top < 1e8 ? min_top : 0.0);
    add(pre + "no_surface_or_ice", from >= 0.0 && ice == 0 && breaches == 0, detail);
    if (end >= 0.0 && k == rules.profiles) r.holds_done_s = end;
    profile_start = end >= 0.0 ? end : to;
  }
  r.depth_bias_m = bias_n ? bias_sum / bias_n : 0.0;
  if (r.holds_done_s >= 0.0 && r.go_accepted_s >= 0.0)
    r.hold_mission_time_s = r.holds_done_s - r.go_accepted_s;
  add("profiles_completed", complete >= rules.profiles,
      std::to_string(complete) + " of " + std::to_string(rules.profiles) +
          " profiles with both holds (packets checked on ground truth)");
  add("pre_descent_packet", r.packets.pre_descent, "received at the station before the first descent");
  const int counted = r.packets.judge > 0 ? r.packets.judge : r.packets.downloaded;
  add("min_20_packets", counted >= config::MIN_JUDGE_PACKETS,
      std::to_string(counted) + (r.packets.judge > 0 ? " judge packets downloaded" : " records downloaded"));
  add("data_recovered", r.packets.stop_data,
      r.packets.stop_data ? "LISTENING ended with STOP_DATA" : "no STOP_DATA");
  r.pass = std::all_of(r.requirements.begin(), r.requirements.end(),
                       [](const RequirementResult& q) { return q.pass; });
}

}  // namespace

MissionResult runMission(const Scenario& scenario, const MissionOptions& options) {
  const auto wall0 = std::chrono::steady_clock::now();
  const bool temp = options.data_dir.empty();
  const std::string data_dir = temp ? makeTempDir() : options.data_dir;
  MissionResult r;
  r.scenario_json = scenarioToJson(scenario);
  r.seed = scenario.sim.seed;
  {
    WorldOptions wo;
    wo.data_dir = data_dir;
    wo.record_trace = true;  // the report maps records onto the truth; CSV rows come from it too
    wo.log = options.log;
    wo.log_espa_console = static_cast<bool>(options.log);
    World world(scenario.sim, wo);
    VirtualStation station(scenario.run, options.send_go);
    world.begin();
    double settle_until = -1.0;
    while (true) {
      world.step();
      station.poll(world.nowS(), world.stationPort());
      if (station.finished() && settle_until < 0.0) settle_until = world.nowS() + scenario.run.settle_s;
      if (settle_until >= 0.0 && world.nowS() >= settle_until) break;
    }
    r.sim_time_s = world.nowS();
    r.gave_up = station.giveUpReason();
    r.setup_replies = station.setupReplies();
    r.go_accepted_s = station.goAcceptedS();
    r.back_with_data_s = station.backWithDataS();
    r.download_done_s = station.downloadDoneS();
    r.holds = world.judge().holds();
    r.profiles = world.judge().profiles();
    r.contacts = world.plant().contacts();
    r.faults = world.faults();
    r.link = world.link().stats();
    r.espa_boots = world.espaBoots();
    r.final_step_error = world.stepper().position() -
                         std::llround(world.stepper().truePositionMm() * scenario.sim.actuator.steps_per_mm);
    r.missed_steps = world.stepper().missedSteps();
    r.blocked_steps = world.stepper().blockedSteps();
    r.trace = world.trace();
    r.lines = station.lines();
    collectPackets(station, r);
    if (r.go_accepted_s >= 0.0) {
      double end = r.back_with_data_s;
      if (end < 0.0 && !r.profiles.empty() && r.profiles.back().end_s >= 0.0) end = r.profiles.back().end_s;
      if (end < 0.0) end = r.sim_time_s;
      r.mission_time_s = end - r.go_accepted_s;
    }
    judgeRequirements(r, world.judge().rules(), world.iceClearedS());
  }
  const FlashRows flash = countFlashRows(data_dir);
  r.packets.flash_rows = flash.rows;
  r.packets.flash_replayable = flash.replayable;
  r.packets.torn_rows = flash.torn;
  if (temp && !data_dir.empty()) {
    std::error_code ec;
    fsys::remove_all(data_dir, ec);
  }
  if (!options.record_trace) r.trace.clear();
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

}  // namespace fs::sim
