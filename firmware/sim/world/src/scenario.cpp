#include "sim/scenario.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace fs::sim {

namespace {
constexpr const char* kFaultKinds =
    "link_drop, serial_close, espa_reset, pressure_stick, lose_steps, battery_sag, pressure_invalid, "
    "tof_dropout, retrieve, profile_power_cut";

using nlohmann::json;

struct ParamRef {
  std::string path;
  enum Kind { Double, Int, Bool, String, U64 } kind;
  void* ptr;
};

std::vector<ParamRef> paramTable(Scenario& sc) {
  SimParams& p = sc.sim;
  RunParams& r = sc.run;
  auto d = [](const char* path, double& v) { return ParamRef{path, ParamRef::Double, &v}; };
  auto i = [](const char* path, int& v) { return ParamRef{path, ParamRef::Int, &v}; };
  auto b = [](const char* path, bool& v) { return ParamRef{path, ParamRef::Bool, &v}; };
  auto s = [](const char* path, std::string& v) { return ParamRef{path, ParamRef::String, &v}; };
  return {
      ParamRef{"seed", ParamRef::U64, &p.seed},
      s("name", sc.name),
      d("hull.length_m", p.hull.length_m),
      d("hull.diameter_m", p.hull.diameter_m),
      d("hull.volume_full_m3", p.hull.volume_full_m3),
      d("hull.mass_kg", p.hull.mass_kg),
      d("hull.compression_m3_per_m", p.hull.compression_m3_per_m),
      d("hull.air_volume_m3", p.hull.air_volume_m3),
      d("hull.thermal_alpha_per_k", p.hull.thermal_alpha_per_k),
      d("hull.initial_temperature_c", p.hull.initial_temperature_c),
      d("hull.thermal_tau_s", p.hull.thermal_tau_s),
      d("hydro.drag_coefficient", p.hydro.drag_coefficient),
      d("hydro.added_mass_coefficient", p.hydro.added_mass_coefficient),
      d("hydro.linear_drag_n_s_per_m", p.hydro.linear_drag_n_s_per_m),
      d("hydro.surface_damping_n_s_per_m", p.hydro.surface_damping_n_s_per_m),
      d("hydro.current_sigma_m_s", p.hydro.current_sigma_m_s),
      d("hydro.current_tau_s", p.hydro.current_tau_s),
      s("water.kind", p.water.kind),
      d("water.density_kg_m3", p.water.density_kg_m3),
      d("water.temperature_c", p.water.temperature_c),
      d("water.density_per_k", p.water.density_per_k),
      d("water.atmosphere_mbar", p.water.atmosphere_mbar),
      d("water.reference_temperature_c", p.water.reference_temperature_c),
      d("pool.depth_m", p.pool.depth_m),
      b("pool.ice_enabled", p.pool.ice_enabled),
      d("pool.ice_depth_m", p.pool.ice_depth_m),
      d("pool.ice_arm_top_depth_m", p.pool.ice_arm_top_depth_m),
      b("pool.ice_clear_after_mission", p.pool.ice_clear_after_mission),
      d("pool.contact_stiffness_n_per_m", p.pool.contact_stiffness_n_per_m),
      d("pool.contact_damping_n_s_per_m", p.pool.contact_damping_n_s_per_m),
      d("pool.initial_top_depth_m", p.pool.initial_top_depth_m),
      b("pool.held_until_mission", p.pool.held_until_mission),
      d("pool.release_at_s", p.pool.release_at_s),
      d("actuator.syringe_volume_m3", p.actuator.syringe_volume_m3),
      d("actuator.travel_mm", p.actuator.travel_mm),
      d("actuator.steps_per_mm", p.actuator.steps_per_mm),
      d("actuator.back_stop_mm", p.actuator.back_stop_mm),
      d("actuator.front_stop_mm", p.actuator.front_stop_mm),
      d("actuator.initial_position_mm", p.actuator.initial_position_mm),
      d("actuator.max_speed_hz", p.actuator.max_speed_hz),
      d("actuator.miss_probability", p.actuator.miss_probability),
      d("actuator.miss_speed_fraction", p.actuator.miss_speed_fraction),
      d("actuator.tof_home_mm", p.actuator.tof_home_mm),
      d("actuator.tof_noise_mm", p.actuator.tof_noise_mm),
      d("actuator.tof_dropout_probability", p.actuator.tof_dropout_probability),
      d("actuator.tof_rate_hz", p.actuator.tof_rate_hz),
      d("pressure.rate_hz", p.pressure.rate_hz),
      d("pressure.latency_s", p.pressure.latency_s),
      d("pressure.noise_mbar", p.pressure.noise_mbar),
      d("pressure.quantum_mbar", p.pressure.quantum_mbar),
      d("pressure.bias_mbar", p.pressure.bias_mbar),
      d("pressure.port_below_top_m", p.pressure.port_below_top_m),
      d("pressure.max_mbar", p.pressure.max_mbar),
      d("battery.full_v", p.battery.full_v),
      d("battery.drain_v_per_h", p.battery.drain_v_per_h),
      d("battery.internal_ohm", p.battery.internal_ohm),
      d("battery.noise_mv", p.battery.noise_mv),
      d("power.boards_a", p.power.boards_a),
      d("power.driver_quiescent_a", p.power.driver_quiescent_a),
      d("power.phase_current_a", p.power.phase_current_a),
      d("power.coil_ohm", p.power.coil_ohm),
      d("power.driver_ohm", p.power.driver_ohm),
      d("power.plunger_friction_n", p.power.plunger_friction_n),
      d("power.screw_efficiency", p.power.screw_efficiency),
      d("power.gear_efficiency", p.power.gear_efficiency),
      d("power.noise_ma", p.power.noise_ma),
      d("radio.antenna_above_top_m", p.radio.antenna_above_top_m),
      d("radio.latency_ms", p.radio.latency_ms),
      d("radio.loss_rate", p.radio.loss_rate),
      i("radio.mac_retries", p.radio.mac_retries),
      d("radio.burst_per_min", p.radio.burst_per_min),
      d("radio.burst_mean_s", p.radio.burst_mean_s),
      d("radio.rssi_clear_dbm", p.radio.rssi_clear_dbm),
      d("radio.rssi_edge_dbm", p.radio.rssi_edge_dbm),
      d("radio.rssi_noise_db", p.radio.rssi_noise_db),
      d("radio.edge_loss_height_m", p.radio.edge_loss_height_m),
      i("loop.physics_step_us", p.loop.physics_step_us),
      i("loop.app_tick_ms", p.loop.app_tick_ms),
      d("loop.truth_sample_s", p.loop.truth_sample_s),
      d("run.go_at_s", r.go_at_s),
      d("run.go_retry_s", r.go_retry_s),
      d("run.status_poll_s", r.status_poll_s),
      d("run.max_sim_s", r.max_sim_s),
      b("run.download", r.download),
      b("run.go", r.go),
      d("run.download_timeout_s", r.download_timeout_s),
      d("run.settle_s", r.settle_s),
  };
}

std::string validPaths(const std::vector<ParamRef>& table, const std::string& prefix) {
  std::string out;
  for (const ParamRef& ref : table) {
    if (!prefix.empty() && ref.path.rfind(prefix, 0) != 0) continue;
    out += (out.empty() ? "" : ", ") + ref.path;
  }
  return out;
}

ParamRef* findRef(std::vector<ParamRef>& table, const std::string& path) {
  for (ParamRef& ref : table)
    if (ref.path == path) return &ref;
  return nullptr;
}

[[noreturn]] void unknownKey(std::vector<ParamRef>& table, const std::string& path,
                             const std::string& origin) {
  const size_t dot = path.find('.');
  const std::string group = dot == std::string::npos ? "" : path.substr(0, dot + 1);
  std::string valid = validPaths(table, group);
  if (valid.empty()) valid = validPaths(table, "");
  throw ScenarioError(origin + ": unknown parameter '" + path + "'; valid: " + valid + ", faults");
}

void setFromJson(ParamRef& ref, const json& v, const std::string& origin) {
  const std::string where = origin + ": '" + ref.path + "' ";
  switch (ref.kind) {
    case ParamRef::Double:
      if (!v.is_number()) throw ScenarioError(where + "must be a number, got " + v.dump());
      *static_cast<double*>(ref.ptr) = v.get<double>();
      break;
    case ParamRef::Int:
      if (!v.is_number_integer()) throw ScenarioError(where + "must be an integer, got " + v.dump());
      *static_cast<int*>(ref.ptr) = v.get<int>();
      break;
    case ParamRef::U64:
      if (!v.is_number_unsigned())
        throw ScenarioError(where + "must be a non-negative integer, got " + v.dump());
      *static_cast<uint64_t*>(ref.ptr) = v.get<uint64_t>();
      break;
    case ParamRef::Bool:
      if (!v.is_boolean()) throw ScenarioError(where + "must be true or false, got " + v.dump());
      *static_cast<bool*>(ref.ptr) = v.get<bool>();
      break;
    case ParamRef::String:
      if (!v.is_string()) throw ScenarioError(where + "must be a string, got " + v.dump());
      *static_cast<std::string*>(ref.ptr) = v.get<std::string>();
      break;
  }
}

Fault faultFromJson(const json& j, const std::string& origin) {
  if (!j.is_object())
    throw ScenarioError(origin +
                        ": each fault must be an object like {\"kind\": \"link_drop\", \"at_s\": 60}");
  Fault f;
  bool have_kind = false, have_at = false;
  for (const auto& [key, v] : j.items()) {
    if (key == "kind") {
      if (!v.is_string() || !parseFaultKind(v.get<std::string>(), f.kind))
        throw ScenarioError(origin + ": fault kind " + v.dump() + " unknown; valid: " + kFaultKinds);
      have_kind = true;
    } else if (key == "at_s" || key == "duration_s" || key == "value") {
      if (!v.is_number())
        throw ScenarioError(origin + ": fault '" + key + "' must be a number, got " + v.dump());
      (key == "at_s" ? f.at_s : key == "duration_s" ? f.duration_s : f.value) = v.get<double>();
      have_at |= key == "at_s";
    } else {
      throw ScenarioError(origin + ": unknown fault field '" + key +
                          "'; valid: kind, at_s, duration_s, value");
    }
  }
  if (!have_kind || !have_at) throw ScenarioError(origin + ": a fault needs at least \"kind\" and \"at_s\"");
  if (f.at_s < 0.0 || f.duration_s < 0.0) throw ScenarioError(origin + ": fault times must be >= 0");
  return f;
}

void applyObject(Scenario& sc, std::vector<ParamRef>& table, const json& obj, const std::string& prefix,
                 const std::string& origin) {
  for (const auto& [key, v] : obj.items()) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    if (path == "faults") {
      if (!v.is_array()) throw ScenarioError(origin + ": 'faults' must be an array");
      for (const json& f : v) sc.sim.faults.push_back(faultFromJson(f, origin));
      continue;
    }
    if (path == "run.setup") {
      if (!v.is_array()) throw ScenarioError(origin + ": 'run.setup' must be an array of command lines");
      for (const json& line : v) {
        if (!line.is_string() || line.get<std::string>().empty() ||
            line.get<std::string>().find('\n') != std::string::npos)
          throw ScenarioError(origin + ": 'run.setup' entries must be single command lines, got " +
                              line.dump());
        sc.run.setup.push_back(line.get<std::string>());
      }
      continue;
    }
    if (path == "description" || path == "$comment") continue;  // free text for people
    if (v.is_object()) {
      applyObject(sc, table, v, path, origin);
      continue;
    }
    ParamRef* ref = findRef(table, path);
    if (!ref) unknownKey(table, path, origin);
    setFromJson(*ref, v, origin);
  }
}

void validate(const Scenario& sc, const std::string& origin) {
  const SimParams& p = sc.sim;
  if (p.water.kind != "fresh" && p.water.kind != "salt")
    throw ScenarioError(origin + ": water.kind must be \"fresh\" or \"salt\", got \"" + p.water.kind + "\"");
  if (p.loop.physics_step_us < 50 || p.loop.physics_step_us > 20000)
    throw ScenarioError(origin + ": loop.physics_step_us must be in [50, 20000]");
  if (p.loop.app_tick_ms < 1 || p.loop.app_tick_ms > 100)
    throw ScenarioError(origin + ": loop.app_tick_ms must be in [1, 100]");
  if (p.loop.app_tick_ms * 1000 % p.loop.physics_step_us != 0)
    throw ScenarioError(origin + ": loop.app_tick_ms must be a whole number of loop.physics_step_us");
  if (p.hull.mass_kg <= 0.0 || p.hull.volume_full_m3 <= 0.0 || p.hull.length_m <= 0.0 ||
      p.hull.diameter_m <= 0.0)
    throw ScenarioError(origin + ": hull mass, volume, length and diameter must be > 0");
  if (p.radio.loss_rate < 0.0 || p.radio.loss_rate > 1.0)
    throw ScenarioError(origin + ": radio.loss_rate must be in [0, 1]");
  const PowerParams& w = p.power;
  if (!(w.screw_efficiency > 0.0 && w.screw_efficiency <= 1.0 && w.gear_efficiency > 0.0 &&
        w.gear_efficiency <= 1.0))
    throw ScenarioError(origin + ": power.screw_efficiency and power.gear_efficiency must be in (0, 1]");
  if (w.boards_a < 0.0 || w.driver_quiescent_a < 0.0 || w.phase_current_a < 0.0 || w.coil_ohm < 0.0 ||
      w.driver_ohm < 0.0 || w.plunger_friction_n < 0.0 || w.noise_ma < 0.0)
    throw ScenarioError(origin + ": power.* currents, resistances, friction and noise must be >= 0");
  if (p.loop.truth_sample_s <= 0.0) throw ScenarioError(origin + ": loop.truth_sample_s must be > 0");
}

}  // namespace

void applyScenarioJson(Scenario& sc, const std::string& json_text, const std::string& origin) {
  json j;
  try {
    j = json::parse(json_text);
  } catch (const json::parse_error& e) {
    throw ScenarioError(origin + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw ScenarioError(origin + ": a scenario must be a JSON object");
  auto table = paramTable(sc);
  applyObject(sc, table, j, "", origin);
  validate(sc, origin);
}

void loadScenarioFile(Scenario& sc, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path + ": cannot open scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  applyScenarioJson(sc, ss.str(), path);
}

void applyOverride(Scenario& sc, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError("--set '" + assignment + "': expected path=value, e.g. hull.mass_kg=4.71");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  auto table = paramTable(sc);
  ParamRef* ref = findRef(table, path);
  if (!ref) unknownKey(table, path, "--set");
  json v;
  if (ref->kind == ParamRef::String) {
    v = text;
  } else {
    try {
      v = json::parse(text);
    } catch (const json::parse_error&) {
      throw ScenarioError("--set " + path + ": '" + text + "' is not a value of the right type");
    }
  }
  setFromJson(*ref, v, "--set");
  validate(sc, "--set " + path);
}

Fault parseFaultSpec(const std::string& spec) {
  const std::string usage =
      "--fault '" + spec +
      "': expected kind@at_s[:duration_s[:value]], e.g. link_drop@60:20, lose_steps@90::500; kinds: " +
      std::string(kFaultKinds);
  const size_t at = spec.find('@');
  if (at == std::string::npos) throw ScenarioError(usage);
  Fault f;
  if (!parseFaultKind(spec.substr(0, at), f.kind)) throw ScenarioError(usage);
  std::vector<std::string> parts;
  std::stringstream ss(spec.substr(at + 1));
  for (std::string part; std::getline(ss, part, ':');) parts.push_back(part);
  double* fields[] = {&f.at_s, &f.duration_s, &f.value};
  if (parts.empty() || parts.size() > 3 || parts[0].empty()) throw ScenarioError(usage);
  for (size_t k = 0; k < parts.size(); ++k) {
    if (parts[k].empty()) continue;
    size_t used = 0;
    try {
      *fields[k] = std::stod(parts[k], &used);
    } catch (const std::exception&) {
      throw ScenarioError(usage);
    }
    if (used != parts[k].size() || !std::isfinite(*fields[k])) throw ScenarioError(usage);
  }
  if (f.at_s < 0.0 || f.duration_s < 0.0) throw ScenarioError(usage);
  return f;
}

std::string describeParams(const Scenario& sc) {
  Scenario copy = sc;
  std::string out;
  for (const ParamRef& ref : paramTable(copy)) {
    out += ref.path + " = ";
    switch (ref.kind) {
      case ParamRef::Double:
        out += json(*static_cast<double*>(ref.ptr)).dump();
        break;
      case ParamRef::Int:
        out += std::to_string(*static_cast<int*>(ref.ptr));
        break;
      case ParamRef::U64:
        out += std::to_string(*static_cast<uint64_t*>(ref.ptr));
        break;
      case ParamRef::Bool:
        out += *static_cast<bool*>(ref.ptr) ? "true" : "false";
        break;
      case ParamRef::String:
        out += json(*static_cast<std::string*>(ref.ptr)).dump();
        break;
    }
    out += "\n";
  }
  return out;
}

std::string scenarioToJson(const Scenario& sc) {
  Scenario copy = sc;
  json j = json::object();
  for (const ParamRef& ref : paramTable(copy)) {
    json* node = &j;
    std::stringstream ss(ref.path);
    std::vector<std::string> keys;
    for (std::string k; std::getline(ss, k, '.');) keys.push_back(k);
    for (size_t k = 0; k + 1 < keys.size(); ++k) node = &(*node)[keys[k]];
    json& leaf = (*node)[keys.back()];
    switch (ref.kind) {
      case ParamRef::Double:
        leaf = *static_cast<double*>(ref.ptr);
        break;
      case ParamRef::Int:
        leaf = *static_cast<int*>(ref.ptr);
        break;
      case ParamRef::U64:
        leaf = *static_cast<uint64_t*>(ref.ptr);
        break;
      case ParamRef::Bool:
        leaf = *static_cast<bool*>(ref.ptr);
        break;
      case ParamRef::String:
        leaf = *static_cast<std::string*>(ref.ptr);
        break;
    }
  }
  json faults = json::array();
  for (const Fault& f : sc.sim.faults)
    faults.push_back(
        {{"kind", faultName(f.kind)}, {"at_s", f.at_s}, {"duration_s", f.duration_s}, {"value", f.value}});
  j["faults"] = faults;
  j["run"]["setup"] = sc.run.setup;
  return j.dump();
}

}  // namespace fs::sim
