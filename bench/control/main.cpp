// bench/control: Monte-Carlo of the depth controllers over floats drawn from physics.md's ranges.
// Every float flies the full two-profile MATE mission once per controller, from the same plant
// parameters and noise seed. Prints a table and writes bench/out/control.json.
//   control_bench [--floats N] [--out PATH] [--seed S] [--plant sim|control] [--capture M]
//                 [--set NAME=VALUE]... [--trace FLOAT_INDEX]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "config.h"
#include "control/cascade_controller.h"
#include "control/pid.h"
#include "control/supervisor.h"
#include "mission.h"
#include "population.h"

#ifndef CONTROL_BENCH_DEFAULT_OUT
#define CONTROL_BENCH_DEFAULT_OUT "bench/out/control.json"
#endif

namespace {

using fs::bench::MissionResult;

struct Summary {
  Summary(const char* n, const char* d) : name(n), description(d) {}
  std::string name;
  std::string description;
  int floats = 0;
  int passed = 0;
  uint32_t contacts = 0;
  int floats_with_contact = 0;
  double worst_rms = 0.0;
  double worst_max = 0.0;
  int windows = 0;
  std::vector<double> times;
  double travel_sum = 0.0;
  double min_top = 1e9;

  void add(const MissionResult& r) {
    ++floats;
    if (r.pass) ++passed;
    contacts += r.contacts;
    if (r.contacts > 0) ++floats_with_contact;
    for (int i = 0; i < r.hold_count; ++i) {
      if (!r.holds[i].completed) continue;
      ++windows;
      worst_rms = std::max(worst_rms, r.holds[i].rms_m);
      worst_max = std::max(worst_max, r.holds[i].max_m);
    }
    times.push_back(r.mission_time_s);
    travel_sum += r.piston_travel_mm;
    min_top = std::min(min_top, r.min_top_m);
  }
  double median() const {
    std::vector<double> t = times;
    std::sort(t.begin(), t.end());
    if (t.empty()) return 0.0;
    const size_t n = t.size();
    return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
  }
  double passRate() const { return floats ? static_cast<double>(passed) / floats : 0.0; }
  double travel() const { return floats ? travel_sum / floats : 0.0; }
};

void ensureParentDir(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return;
  const std::string cmd = "mkdir -p '" + path.substr(0, slash) + "'";
  if (std::system(cmd.c_str()) != 0)
    std::fprintf(stderr, "control_bench: cannot create the folder of %s\n", path.c_str());
}

std::string jsonNumberOrNull(double v, int windows, const char* fmt) {
  if (windows == 0) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

int usage(const char* argv0, const char* why) {
  std::fprintf(stderr,
               "control_bench: %s\nusage: %s [--floats N>=1] [--out PATH] [--seed S] [--plant sim|control]\n"
               "       [--capture METRES] [--set NAME=VALUE]... [--trace FLOAT_INDEX]\n",
               why, argv0);
  return 2;
}

// The mission as the firmware sequences it, with the controllers flown through it.
struct Run {
  Run(const char* k, const char* t) : key(k), title(t) {}
  const char* key;
  const char* title;
  Summary cascade{"cascade", "EKF + tanh guidance + model-inverting inner loop + ice supervisor"};
  Summary pid{"pid_seed", "firmware PID, seed defaults Kp 0.17 Ki 0 Kd 0.13 aD 0.25 uNeutral 0.011"};
  Summary pid_trim{"pid_seed_trimmed", "same PID gains, uNeutral set to each float's true neutral"};
  Summary pid_guard{"pid_trim_guarded", "pid_seed_trimmed behind the ice-ceiling supervisor alone"};
  uint32_t interventions = 0;
  int failsafe_floats = 0;
};

void printRun(const Run& run) {
  std::printf("\n== %s ==\n", run.title);
  std::printf("%-17s %6s %7s %8s %10s %10s %10s %9s %10s %8s\n", "controller", "floats", "pass", "contacts",
              "fl.contact", "holdRMS_m", "holdMax_m", "median_s", "travel_mm", "minTop_m");
  for (const Summary* s : {&run.cascade, &run.pid, &run.pid_trim, &run.pid_guard}) {
    char rms[16] = "-";
    char mx[16] = "-";
    if (s->windows > 0) {
      std::snprintf(rms, sizeof rms, "%.4f", s->worst_rms);
      std::snprintf(mx, sizeof mx, "%.4f", s->worst_max);
    }
    char top[16] = "-";
    if (s->min_top < 1e8) std::snprintf(top, sizeof top, "%.3f", s->min_top);
    std::printf("%-17s %6d %6.1f%% %8u %10d %10s %10s %9.1f %10.0f %8s\n", s->name.c_str(), s->floats,
                100.0 * s->passRate(), s->contacts, s->floats_with_contact, rms, mx, s->median(), s->travel(),
                top);
  }
  std::printf(
      "cascade: supervisor interventions %u (all floats), floats entering fail-safe %d, shallowest top\n"
      "after the first dive %.3f m.\n",
      run.interventions, run.failsafe_floats, run.cascade.min_top);
}

void writeControllers(FILE* json, const Run& run, const char* indent) {
  const Summary* rows[] = {&run.cascade, &run.pid, &run.pid_trim, &run.pid_guard};
  const size_t n = sizeof rows / sizeof rows[0];
  for (size_t i = 0; i < n; ++i) {
    const Summary* s = rows[i];
    std::fprintf(json,
                 "%s\"%s\": {\"floats\": %d, \"pass_rate\": %.4f, \"ice_contacts\": %u, \"hold_rms_m\": %s, "
                 "\"hold_max_m\": %s, \"mission_time_median_s\": %.1f, \"piston_travel_mm\": %.1f, "
                 "\"description\": \"%s\"}%s\n",
                 indent, s->name.c_str(), s->floats, s->passRate(), s->contacts,
                 jsonNumberOrNull(s->worst_rms, s->windows, "%.5f").c_str(),
                 jsonNumberOrNull(s->worst_max, s->windows, "%.5f").c_str(), s->median(), s->travel(),
                 s->description.c_str(), i + 1 < n ? "," : "");
  }
}

}  // namespace

int main(int argc, char** argv) {
  int floats = 200;
  uint32_t seed0 = 1;
  std::string out = CONTROL_BENCH_DEFAULT_OUT;
  int trace_float = -1;                // writes control_trace.csv beside --out for that float (cascade)
  std::vector<std::string> overrides;  // cascade parameters NAME=VALUE (tuning sweeps)
  fs::bench::MissionRules base_rules;
  fs::bench::PlantModel model =
      fs::bench::simPlantAvailable() ? fs::bench::PlantModel::Sim : fs::bench::PlantModel::Control;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--floats") == 0 && has_value) {
      floats = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--out") == 0 && has_value) {
      out = argv[++i];
    } else if (std::strcmp(argv[i], "--seed") == 0 && has_value) {
      seed0 = static_cast<uint32_t>(std::strtoul(argv[++i], nullptr, 10));
    } else if (std::strcmp(argv[i], "--plant") == 0 && has_value) {
      const std::string m = argv[++i];
      if (m == "sim" && fs::bench::simPlantAvailable()) {
        model = fs::bench::PlantModel::Sim;
      } else if (m == "control") {
        model = fs::bench::PlantModel::Control;
      } else {
        return usage(argv[0], "--plant must be sim (when built with float_sim_models) or control");
      }
    } else if (std::strcmp(argv[i], "--capture") == 0 && has_value) {
      base_rules.capture_m = std::atof(argv[++i]);
    } else if (std::strcmp(argv[i], "--set") == 0 && has_value) {
      overrides.push_back(argv[++i]);
    } else if (std::strcmp(argv[i], "--trace") == 0 && has_value) {
      trace_float = std::atoi(argv[++i]);
    } else {
      return usage(argv[0], (std::string("unknown or incomplete argument ") + argv[i]).c_str());
    }
  }
  if (floats < 1) return usage(argv[0], "--floats must be >= 1");
  if (!(base_rules.capture_m > 0.0 && base_rules.capture_m < base_rules.tolerance_m)) {
    return usage(argv[0], "--capture must be between 0 and the 0.33 m tolerance");
  }
  for (const std::string& o : overrides) {
    const size_t eq = o.find('=');
    if (eq == std::string::npos) return usage(argv[0], "--set wants NAME=VALUE");
    if (fs::control::findCascadeParam(o.substr(0, eq).c_str()) == nullptr) {
      return usage(argv[0], (std::string("--set ") + o + ": unknown cascade parameter").c_str());
    }
  }
  const bool sim = model == fs::bench::PlantModel::Sim;

  char title[160];
  std::snprintf(title, sizeof title,
                "firmware sequencer (lib/mission): hold timer from capture (%.0f cm), as flown",
                base_rules.capture_m * 100.0);
  std::vector<Run> runs;
  runs.emplace_back("firmware_sequencer", title);

  for (Run& run : runs) {
    for (int k = 0; k < floats; ++k) {
      const fs::bench::FloatDraw f = fs::bench::drawFloat(seed0 + static_cast<uint32_t>(k));
      fs::bench::MissionRules rules = base_rules;
      rules.stepper_speed_hz = f.stepper_speed_hz;
      rules.stepper_accel = f.stepper_accel;
      {
        auto plant = fs::bench::makePlant(model, f);
        fs::control::CascadeController c(fs::bench::cascadeParamsFor(f));
        for (const std::string& o : overrides) {
          const size_t eq = o.find('=');
          char err[160];
          const std::string key = o.substr(0, eq);
          if (c.setParam(key.c_str(), static_cast<float>(std::atof(o.c_str() + eq + 1)), err, sizeof err)) {
            return usage(argv[0], (std::string("--set ") + o + ": " + err).c_str());
          }
        }
        fs::bench::MissionRules traced = rules;
        if (k == trace_float && &run == &runs.front()) {
          const std::string path = out.substr(0, out.find_last_of('/') + 1) + "control_trace.csv";
          ensureParentDir(path);
          traced.trace = std::fopen(path.c_str(), "w");
          if (traced.trace) {
            std::fprintf(traced.trace,
                         "t,leg,z_bot,z_meas,v,u_cmd,u_true,u_bel,b_true,b_hat,v_hat,v_ref,guard,pred_top\n");
          }
        }
        const MissionResult r = fs::bench::flyMission(*plant, c, traced);
        if (traced.trace) std::fclose(traced.trace);
        run.cascade.add(r);
        run.interventions += c.supervisor().interventions();
        if (c.failsafeEntries() > 0) ++run.failsafe_floats;
        double worst_rms = 0.0;
        double worst_max = 0.0;
        for (int i = 0; i < r.hold_count; ++i) {
          worst_rms = std::max(worst_rms, r.holds[i].completed ? r.holds[i].rms_m : 1.0);
          worst_max = std::max(worst_max, r.holds[i].completed ? r.holds[i].max_m : 1.0);
        }
        if (!r.pass || r.contacts > 0 || worst_rms > 0.02 || worst_max > 0.10) {
          std::fprintf(stderr,
                       "%s: cascade float %d: pass %d contacts %u worst hold rms %.3f max %.3f m (1 = hold "
                       "missed) time %.1f s neutral %.2f syringe %.0f mL stroke %.1f s\n",
                       run.key, k, r.pass, r.contacts, worst_rms, worst_max, r.mission_time_s, f.neutral_u,
                       f.syringe_m3 * 1e6, fs::config::MOTOR_MAX_STEPS / f.stepper_speed_hz);
        }
      }
      {
        auto plant = fs::bench::makePlant(model, f);
        fs::control::PidController c(fs::control::defaultPidParams());
        run.pid.add(fs::bench::flyMission(*plant, c, rules));
      }
      {
        auto plant = fs::bench::makePlant(model, f);
        fs::control::PidParams g = fs::control::defaultPidParams();
        g.u_neutral = static_cast<float>(f.neutral_u);
        fs::control::PidController c(g);
        run.pid_trim.add(fs::bench::flyMission(*plant, c, rules));
      }
      {
        auto plant = fs::bench::makePlant(model, f);
        fs::control::PidParams g = fs::control::defaultPidParams();
        g.u_neutral = static_cast<float>(f.neutral_u);
        fs::control::PidController pid(g);
        fs::control::SupervisorParams sp;
        const fs::control::CascadeParams cp = fs::bench::cascadeParamsFor(f);
        sp.estimator.kb_mps2 = cp.kb_mps2;
        sp.stroke_s = cp.stroke_s * cp.guard_stroke_factor;
        fs::control::SupervisedController c(pid, sp);
        run.pid_guard.add(fs::bench::flyMission(*plant, c, rules));
      }
    }
  }

  std::printf(
      "control benchmark: %d floats drawn from physics.md ranges (seed %u), full two-profile MATE\n"
      "mission, shallow target 0.40 m top, same floats and noise for every controller.\n"
      "Plant: %s.\n"
      "holdRMS/holdMax: WORST CASE over all floats and completed 30 s hold windows, true depth error.\n",
      floats, seed0,
      sim ? "firmware/sim float_sim_models (Plant + SimStepper + SimBar02)"
          : "firmware/test/support/control_plant (bench's own physics.md section 2 model)");
  for (const Run& run : runs) printRun(run);
  std::printf(
      "\n- = no hold window completed by any float. contacts = ice contact events (top above the ice\n"
      "plane after the first dive); fl.contact = floats with at least one. median_s = GO to the end of\n"
      "the second shallow hold, or of its timeout. travel_mm = mean true piston travel per float.\n"
      "minTop_m = shallowest true top depth of any float after its first dive (- = never dived).\n");

  ensureParentDir(out);
  FILE* json = std::fopen(out.c_str(), "w");
  if (json == nullptr) {
    std::fprintf(stderr, "control_bench: cannot write %s\n", out.c_str());
    return 1;
  }
  // "controllers" is the first run: the firmware's own sequencer when it is built in.
  std::fprintf(json, "{\n  \"controllers\": {\n");
  writeControllers(json, runs.front(), "    ");
  std::fprintf(json, "  },\n  \"sequencer\": \"%s\",\n", runs.front().key);
  for (size_t i = 1; i < runs.size(); ++i) {
    std::fprintf(json, "  \"%s\": {\"controllers\": {\n", runs[i].key);
    writeControllers(json, runs[i], "    ");
    std::fprintf(json, "  }},\n");
  }
  std::fprintf(json,
               "  \"notes\": {\"hold_error\": \"worst case over floats and completed 30 s hold windows, true "
               "depth\", \"piston_travel\": \"mean per float\", \"plant\": \"%s\", \"capture_m\": %.3f, "
               "\"seed\": %u}\n}\n",
               sim ? "firmware/sim float_sim_models" : "firmware/test/support/control_plant",
               base_rules.capture_m, seed0);
  std::fclose(json);
  std::printf("wrote %s\n", out.c_str());
  bool ok = true;
  for (const Run& run : runs) ok = ok && run.cascade.passRate() == 1.0 && run.cascade.contacts == 0;
  return ok ? 0 : 1;
}
