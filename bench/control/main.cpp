// bench/control: Monte-Carlo of the depth controllers over floats drawn from every range of
// docs/physics.md §3. Each float flies the whole MATE mission in float-sim's world (fs::sim::runMission:
// the firmware's FloatApp, sequencer and motion code with ESPB, the radio and a virtual station,
// exactly as `float-sim run --go`), once per controller, with the same truth and seed; the team's
// configuration reaches the firmware as CASCADE_SET commands before GO. Judged by float-sim's
// verdict (hold packets on reported and true depth). Prints a table and writes bench/out/control.json.
// Beside the fresh-water floats, --wc-floats floats fly in World Championship water (salt, SG
// 1.020-1.030, the team's setting 1.025) with the first controller; both are under "venues".
//   control_bench [--floats N] [--seed S] [--jobs J] [--out PATH] [--controllers cascade,pid]
//                 [--min-pass RATE] [--report-float INDEX] [--scenario-float INDEX] [--wc-floats N]
// --report-float writes that float's float-sim report and truth CSV (cascade) beside --out and exits.
// Somewhat over 400 lines: the options, the flights on both cores and the JSON are one program's
// steps; population.cpp holds the floats.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "population.h"
#include "sim/mission_run.h"

#ifndef CONTROL_BENCH_DEFAULT_OUT
#define CONTROL_BENCH_DEFAULT_OUT "bench/out/control.json"
#endif

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct FloatResult {
  bool pass = false;
  std::string failed;  // first failed requirement
  int ice = 0;
  int breaches = 0;
  double worst_rms = -1.0;  // over the holds with a judged window; < 0: none
  double worst_max = -1.0;
  double mission_s = kInf;  // GO -> last packet of the last hold; inf when the holds never ended
  double travel_mm = 0.0;
  double bias_m = 0.0;
  bool has_bias = false;
};

FloatResult fly(const fs::bench::FloatCase& f, const std::string& controller, bool nominal,
                const std::vector<std::string>& extra) {
  fs::sim::Scenario sc = f.scenario;
  if (!nominal) sc.run.setup = fs::bench::setupFor(f, controller);
  sc.run.setup.insert(sc.run.setup.end(), extra.begin(), extra.end());
  if (nominal && controller == "pid") sc.run.setup = {"CONTROLLER_SET pid"};
  fs::sim::MissionOptions opt;
  opt.record_trace = true;
  const fs::sim::MissionResult r = fs::sim::runMission(sc, opt);
  for (const std::string& reply : r.setup_replies) {
    if (reply.find("-> ERR") != std::string::npos) {  // a configuration the firmware refused: no result
      std::fprintf(stderr, "control_bench: %s refused a setup command: %s\n", sc.name.c_str(), reply.c_str());
      std::exit(3);
    }
  }
  FloatResult out;
  out.pass = r.pass;
  for (const fs::sim::RequirementResult& q : r.requirements)
    if (!q.pass && out.failed.empty()) out.failed = q.name + ": " + q.detail;
  if (!r.gave_up.empty() && out.failed.empty()) out.failed = "gave up: " + r.gave_up;
  out.ice = r.ice_contacts;
  out.breaches = r.surface_breaches;
  for (const fs::sim::PacketHold& h : r.packet_holds) {
    if (h.samples <= 0) continue;
    out.worst_rms = std::max(out.worst_rms, h.rms_m);
    out.worst_max = std::max(out.worst_max, h.max_m);
    out.has_bias = true;
  }
  out.bias_m = r.depth_bias_m;
  if (r.hold_mission_time_s >= 0.0) out.mission_s = r.hold_mission_time_s;
  // Piston travel from GO to the end of the holds (or of the run), from the 10 Hz truth trace.
  const double end = r.holds_done_s >= 0.0 ? r.holds_done_s : r.sim_time_s;
  for (size_t i = 1; i < r.trace.size(); ++i) {
    if (r.trace[i].t_s < r.go_accepted_s || r.trace[i].t_s > end) continue;
    out.travel_mm += std::fabs(r.trace[i].u_true - r.trace[i - 1].u_true) * sc.sim.actuator.travel_mm;
  }
  return out;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  if (std::isinf(v[hi]) || std::isinf(v[lo])) return kInf;
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

struct Summary {
  std::string name;
  std::string description;
  std::vector<FloatResult> results;

  int passed() const {
    int n = 0;
    for (const FloatResult& r : results) n += r.pass;
    return n;
  }
  double passRate() const { return results.empty() ? 0.0 : static_cast<double>(passed()) / results.size(); }
  int sum(int FloatResult::* field) const {
    int n = 0;
    for (const FloatResult& r : results) n += r.*field;
    return n;
  }
  double worst(double FloatResult::* field) const {
    double w = -1.0;
    for (const FloatResult& r : results) w = std::max(w, r.*field);
    return w;
  }
  std::vector<double> times() const {
    std::vector<double> t;
    for (const FloatResult& r : results) t.push_back(r.mission_s);
    return t;
  }
  double travel() const {
    double s = 0.0;
    for (const FloatResult& r : results) s += r.travel_mm;
    return results.empty() ? 0.0 : s / results.size();
  }
  double bias(bool worst_abs) const {
    double s = 0.0, w = 0.0;
    int n = 0;
    for (const FloatResult& r : results) {
      if (!r.has_bias) continue;
      s += r.bias_m;
      w = std::max(w, std::fabs(r.bias_m));
      ++n;
    }
    return worst_abs ? w : (n ? s / n : 0.0);
  }
};

std::string num(double v, const char* fmt) {
  if (std::isinf(v) || std::isnan(v) || v < 0.0) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string cell(double v, const char* fmt) {
  if (std::isinf(v)) return "never";
  if (v < 0.0) return "-";
  return num(v, fmt);
}

void printTable(const std::vector<Summary>& rows) {
  std::printf("%-10s %6s %7s %5s %8s %10s %10s %9s %9s %10s %11s\n", "controller", "floats", "pass", "ice",
              "breaches", "holdRMS_m", "holdMax_m", "median_s", "p95_s", "travel_mm", "bias_mm");
  for (const Summary& s : rows) {
    std::printf("%-10s %6zu %6.1f%% %5d %8d %10s %10s %9s %9s %10.0f %+11.2f\n", s.name.c_str(),
                s.results.size(), 100.0 * s.passRate(), s.sum(&FloatResult::ice),
                s.sum(&FloatResult::breaches), cell(s.worst(&FloatResult::worst_rms), "%.4f").c_str(),
                cell(s.worst(&FloatResult::worst_max), "%.4f").c_str(),
                cell(percentile(s.times(), 0.5), "%.1f").c_str(),
                cell(percentile(s.times(), 0.95), "%.1f").c_str(), s.travel(), 1000.0 * s.bias(false));
  }
}

void ensureParentDir(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return;
  const std::string cmd = "mkdir -p '" + path.substr(0, slash) + "'";
  if (std::system(cmd.c_str()) != 0)
    std::fprintf(stderr, "control_bench: cannot create the folder of %s\n", path.c_str());
}

int usage(const char* argv0, const std::string& why) {
  std::fprintf(
      stderr,
      "control_bench: %s\nusage: %s [--floats N>=1] [--seed S] [--jobs J>=1] [--out PATH]\n"
      "       [--controllers cascade,pid] [--min-pass RATE 0..1] [--set NAME=VALUE]... [--report-float I]\n"
      "       [--scenario-float I]  (float I as a float-sim scenario JSON on stdout) [--wc-floats N>=0]\n",
      why.c_str(), argv0);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  int floats = 300;
  uint32_t seed = 1;
  int jobs = static_cast<int>(std::max(1u, std::min(2u, std::thread::hardware_concurrency())));
  std::string out = CONTROL_BENCH_DEFAULT_OUT;
  std::vector<std::string> controllers = {"cascade", "pid"};
  double min_pass = -1.0;
  int report_float = -1;
  int scenario_float = -1;
  int wc_floats = 100;  // World Championship water: the first controller only  // print float N as a
                        // float-sim scenario (truth + the team's setup) and exit
  std::vector<std::string> extra;  // --set NAME=VALUE: CASCADE_SET lines after the team's config (sweeps)
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    const std::string a = argv[i];
    if (a == "--floats" && has_value) {
      floats = std::atoi(argv[++i]);
    } else if (a == "--seed" && has_value) {
      seed = static_cast<uint32_t>(std::strtoul(argv[++i], nullptr, 10));
    } else if (a == "--jobs" && has_value) {
      jobs = std::atoi(argv[++i]);
    } else if (a == "--out" && has_value) {
      out = argv[++i];
    } else if (a == "--controllers" && has_value) {
      controllers.clear();
      std::string list = argv[++i];
      for (size_t at = 0; at <= list.size();) {
        const size_t comma = std::min(list.find(',', at), list.size());
        const std::string name = list.substr(at, comma - at);
        if (name != "cascade" && name != "pid") return usage(argv[0], "--controllers: cascade and/or pid");
        controllers.push_back(name);
        at = comma + 1;
      }
    } else if (a == "--set" && has_value) {
      std::string kv = argv[++i];
      const size_t eq = kv.find('=');
      if (eq == std::string::npos) return usage(argv[0], "--set wants NAME=VALUE");
      extra.push_back("CASCADE_SET " + kv.substr(0, eq) + " " + kv.substr(eq + 1));
    } else if (a == "--report-float" && has_value) {
      report_float = std::atoi(argv[++i]);
    } else if (a == "--wc-floats" && has_value) {
      wc_floats = std::atoi(argv[++i]);
    } else if (a == "--scenario-float" && has_value) {
      scenario_float = std::atoi(argv[++i]);
    } else if (a == "--min-pass" && has_value) {
      min_pass = std::atof(argv[++i]);
      if (!(min_pass >= 0.0 && min_pass <= 1.0)) return usage(argv[0], "--min-pass must be within 0..1");
    } else {
      return usage(argv[0], "unknown or incomplete argument " + a);
    }
  }
  if (floats < 1) return usage(argv[0], "--floats must be >= 1");
  if (jobs < 1) return usage(argv[0], "--jobs must be >= 1");
  if (wc_floats < 0) return usage(argv[0], "--wc-floats must be >= 0");

  if (scenario_float >= 0) {
    // For the fault matrix (bench/faults.py): the same float flown by float-sim itself, its team's
    // configuration as run.setup, so the station-side path (ESPB's serial) carries it.
    const fs::bench::FloatCase f = fs::bench::drawFloat(seed, static_cast<uint32_t>(scenario_float));
    fs::sim::Scenario sc = f.scenario;
    sc.run.setup = fs::bench::setupFor(f, controllers.front());
    sc.run.setup.insert(sc.run.setup.end(), extra.begin(), extra.end());
    std::printf("%s\n", fs::sim::scenarioToJson(sc).c_str());
    return 0;
  }

  if (report_float >= 0) {
    const fs::bench::FloatCase f = fs::bench::drawFloat(seed, static_cast<uint32_t>(report_float));
    fs::sim::Scenario sc = f.scenario;
    sc.run.setup = fs::bench::setupFor(f, controllers.front());
    sc.run.setup.insert(sc.run.setup.end(), extra.begin(), extra.end());
    const fs::sim::MissionResult r = fs::sim::runMission(sc, fs::sim::MissionOptions{});
    const std::string base =
        out.substr(0, out.find_last_of('/') + 1) + "float_" + std::to_string(report_float);
    ensureParentDir(base);
    std::string err;
    if (FILE* rep = std::fopen((base + "_report.json").c_str(), "w")) {
      std::fputs(fs::sim::reportJson(r, false).c_str(), rep);
      std::fclose(rep);
    }
    if (!fs::sim::writeTruthCsv(r, base + "_truth.csv", err))
      std::fprintf(stderr, "control_bench: %s\n", err.c_str());
    std::printf("float %d (%s): %s; wrote %s_report.json and %s_truth.csv\n", report_float,
                controllers.front().c_str(), r.pass ? "PASS" : "FAIL", base.c_str(), base.c_str());
    return r.pass ? 0 : 1;
  }

  std::vector<fs::bench::FloatCase> cases;
  for (int k = 0; k < floats; ++k) cases.push_back(fs::bench::drawFloat(seed, static_cast<uint32_t>(k)));
  const fs::bench::FloatCase nominal = fs::bench::nominalFloat();

  std::vector<Summary> rows;
  for (const std::string& c : controllers) {
    Summary s;
    s.name = c == "cascade" ? "cascade" : "pid_seed";
    s.description = c == "cascade"
                        ? "EKF + tanh guidance + model-inverting inner loop + ice supervisor"
                        : "firmware PID, seed defaults Kp 0.17 Ki 0 Kd 0.13 aD 0.25 uNeutral 0.011";
    s.results.resize(cases.size());
    rows.push_back(s);
  }
  std::vector<Summary> nominal_rows = rows;
  for (Summary& s : nominal_rows) s.results.resize(1);
  std::vector<fs::bench::FloatCase> wc_cases;
  for (int k = 0; k < wc_floats; ++k)
    wc_cases.push_back(fs::bench::drawWorldChampionshipFloat(seed, static_cast<uint32_t>(k)));
  Summary wc = rows.front();
  wc.results.assign(wc_cases.size(), FloatResult{});

  // Work items: (controller, float); float -1 is the nominal float. Both cores, one World each.
  struct Item {
    size_t row;
    int index;
  };
  std::vector<Item> items;
  for (size_t r = 0; r < rows.size(); ++r) {
    items.push_back({r, -1});
    for (int k = 0; k < floats; ++k) items.push_back({r, k});
  }
  for (int k = 0; k < wc_floats; ++k) items.push_back({rows.size(), k});  // row past the end: the venue
  std::atomic<size_t> next{0};
  std::atomic<size_t> done{0};
  std::mutex print_mutex;
  auto worker = [&] {
    for (size_t i; (i = next.fetch_add(1)) < items.size();) {
      const Item it = items[i];
      const std::string& controller = controllers[it.row < rows.size() ? it.row : 0];
      if (it.row == rows.size()) {
        wc.results[static_cast<size_t>(it.index)] =
            fly(wc_cases[static_cast<size_t>(it.index)], controller, false, extra);
      } else if (it.index < 0) {
        nominal_rows[it.row].results[0] = fly(nominal, controller, true, extra);
      } else {
        rows[it.row].results[static_cast<size_t>(it.index)] =
            fly(cases[static_cast<size_t>(it.index)], controller, false, extra);
      }
      const size_t n = done.fetch_add(1) + 1;
      if (n % 50 == 0 || n == items.size()) {
        std::lock_guard<std::mutex> lock(print_mutex);
        std::fprintf(stderr, "control_bench: %zu of %zu missions flown\n", n, items.size());
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();

  // The population's ranges.
  std::vector<std::pair<std::string, std::pair<double, double>>> ranges;
  for (const fs::bench::FloatCase& f : cases) {
    for (size_t i = 0; i < f.drawn.size(); ++i) {
      if (ranges.size() <= i) ranges.push_back({f.drawn[i].name, {f.drawn[i].value, f.drawn[i].value}});
      ranges[i].second.first = std::min(ranges[i].second.first, f.drawn[i].value);
      ranges[i].second.second = std::max(ranges[i].second.second, f.drawn[i].value);
    }
  }

  std::printf("== %d floats drawn from docs/physics.md section 3 (seed %u), flown in float-sim's world ==\n",
              floats, seed);
  printTable(rows);
  std::printf("\nnominal float (float-sim's default scenario, as `float-sim run --go`):\n");
  printTable(nominal_rows);
  if (wc_floats > 0) {
    std::printf("\nWorld Championship water (%d floats, true SG 1.020-1.030, set 1.025, trimmed in it):\n",
                wc_floats);
    printTable({wc});
  }
  std::printf("\npopulation (min .. max):\n");
  for (const auto& [name, mm] : ranges)
    std::printf("  %-26s %10.4g .. %-10.4g\n", name.c_str(), mm.first, mm.second);
  for (const Summary& s : rows) {
    std::map<std::string, int> reasons;
    for (const FloatResult& r : s.results)
      if (!r.pass) ++reasons[r.failed.substr(0, r.failed.find(':'))];
    if (reasons.empty()) continue;
    std::printf("\n%s failures by first failed check:", s.name.c_str());
    for (const auto& [why, n] : reasons) std::printf(" %s %d;", why.c_str(), n);
    std::printf("\n");
  }
  std::fflush(stdout);

  ensureParentDir(out);
  FILE* json = std::fopen(out.c_str(), "w");
  if (json == nullptr) {
    std::fprintf(stderr, "control_bench: cannot write %s\n", out.c_str());
    return 1;
  }
  auto writeRow = [json](const Summary& s, const char* indent, bool last) {
    std::fprintf(
        json,
        "%s\"%s\": {\"floats\": %zu, \"pass_rate\": %.4f, \"ice_contacts\": %d, \"surface_breaches\": %d, "
        "\"hold_rms_m\": %s, \"hold_max_m\": %s, \"mission_time_median_s\": %s, "
        "\"mission_time_p95_s\": %s, \"piston_travel_mm\": %.1f, \"depth_bias_m\": %.5f, "
        "\"depth_bias_max_abs_m\": %.5f, \"description\": \"%s\"}%s\n",
        indent, s.name.c_str(), s.results.size(), s.passRate(), s.sum(&FloatResult::ice),
        s.sum(&FloatResult::breaches), num(s.worst(&FloatResult::worst_rms), "%.5f").c_str(),
        num(s.worst(&FloatResult::worst_max), "%.5f").c_str(),
        num(percentile(s.times(), 0.5), "%.1f").c_str(), num(percentile(s.times(), 0.95), "%.1f").c_str(),
        s.travel(), s.bias(false), s.bias(true), s.description.c_str(), last ? "" : ",");
  };
  std::fprintf(json, "{\n  \"bench\": \"control\",\n  \"floats\": %d,\n  \"seed\": %u,\n", floats, seed);
  std::fprintf(
      json,
      "  \"model\": \"float-sim world: FloatApp + sequencer + motion, BridgeApp, radio, virtual station; "
      "verdict on hold packets, reported and true depth\",\n");
  std::fprintf(json, "  \"population\": {");
  for (size_t i = 0; i < ranges.size(); ++i)
    std::fprintf(json, "%s\"%s\": [%.6g, %.6g]", i ? ", " : "", ranges[i].first.c_str(),
                 ranges[i].second.first, ranges[i].second.second);
  std::fprintf(json, "},\n  \"controllers\": {\n");
  for (size_t i = 0; i < rows.size(); ++i) writeRow(rows[i], "    ", i + 1 == rows.size());
  std::fprintf(json, "  },\n  \"nominal\": {\n");
  for (size_t i = 0; i < nominal_rows.size(); ++i)
    writeRow(nominal_rows[i], "    ", i + 1 == nominal_rows.size());
  // The same goals per venue (issue 21): the fresh pool's floats and World Championship water.
  Summary fresh = rows.front();
  fresh.name = "fresh_pool";
  fresh.description = "fresh water 20-30 C, the team's density 995-999 kg/m^3; " + rows.front().name;
  wc.name = "world_championship";
  wc.description = "EGADS salt water, true SG 1.020-1.030, the team's setting 1.025, floats trimmed in it; " +
                   rows.front().name;
  std::fprintf(json, "  },\n  \"venues\": {\n");
  writeRow(fresh, "    ", wc_floats == 0);
  if (wc_floats > 0) writeRow(wc, "    ", true);
  std::fprintf(json, "  }\n}\n");
  std::fclose(json);
  std::printf("\nwrote %s\n", out.c_str());

  // One row per float and controller beside the drawn truth: which float failed, and why.
  const std::string csv_path = out.substr(0, out.find_last_of('/') + 1) + "control_floats.csv";
  if (FILE* csv = std::fopen(csv_path.c_str(), "w")) {
    std::fprintf(csv, "index,controller,pass,ice,breaches,worst_rms_m,worst_max_m,mission_s,bias_m");
    if (!cases.empty())
      for (const fs::bench::Drawn& d : cases.front().drawn) std::fprintf(csv, ",%s", d.name);
    std::fprintf(csv, ",first_failure\n");
    for (const Summary& s : rows) {
      for (size_t k = 0; k < s.results.size(); ++k) {
        const FloatResult& r = s.results[k];
        std::fprintf(csv, "%zu,%s,%d,%d,%d,%.5f,%.5f,%.1f,%.5f", k, s.name.c_str(), r.pass ? 1 : 0, r.ice,
                     r.breaches, r.worst_rms, r.worst_max, std::isinf(r.mission_s) ? -1.0 : r.mission_s,
                     r.bias_m);
        for (const fs::bench::Drawn& d : cases[k].drawn) std::fprintf(csv, ",%.6g", d.value);
        std::string why = r.failed;
        std::replace(why.begin(), why.end(), ',', ';');
        std::fprintf(csv, ",%s\n", why.c_str());
      }
    }
    std::fclose(csv);
    std::printf("wrote %s\n", csv_path.c_str());
  }

  if (min_pass >= 0.0 && !rows.empty() && rows.front().passRate() < min_pass) {
    std::fprintf(stderr, "control_bench: %s pass rate %.3f below --min-pass %.3f\n",
                 rows.front().name.c_str(), rows.front().passRate(), min_pass);
    return 1;
  }
  if (min_pass >= 0.0 && wc_floats > 0 && wc.passRate() < min_pass) {
    std::fprintf(stderr, "control_bench: world_championship pass rate %.3f below --min-pass %.3f\n",
                 wc.passRate(), min_pass);
    return 1;
  }
  return 0;
}
