#include "sim/drill.h"

#include <cmath>
#include <sstream>
#include <vector>

namespace fs::sim {

namespace {

using nlohmann::ordered_json;

constexpr double kMaxDurationS = 86400.0;

ordered_json error(const std::string& line, const std::string& why) {
  return {{"event", "control_error"}, {"command", line}, {"error", why}};
}

bool number(const std::string& text, double& out) {
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return !text.empty() && *end == '\0' && std::isfinite(out);
}

// What VALUE means for a kind, and its valid range; empty: the kind takes no value.
struct ValueRule {
  const char* meaning;
  double min, max;
};

ValueRule valueRule(FaultKind kind) {
  switch (kind) {
    case FaultKind::EspaReset:
      return {"bytes torn off the log's last row", 0.0, 200.0};
    case FaultKind::LoseSteps:
      return {"steps lost", -100000.0, 100000.0};
    case FaultKind::BatterySag:
      return {"volts of extra sag", 0.0, 12.0};
    case FaultKind::ProfilePowerCut:
      return {"bytes of the profile record written before the power goes", 0.0, 4096.0};
    default:
      return {nullptr, 0.0, 0.0};
  }
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string kinds() {
  std::string out;
  for (int k = 0; k <= static_cast<int>(FaultKind::ProfilePowerCut); ++k)
    out += (out.empty() ? "" : ", ") + std::string(faultName(static_cast<FaultKind>(k)));
  return out;
}

double rounded(double v) {
  return std::round(v * 1e6) / 1e6;
}

}  // namespace

bool applyDrill(World& world, const std::string& line, ordered_json& reply) {
  const std::vector<std::string> w = words(line);
  if (w.empty()) return false;
  const std::string& verb = w[0];
  if (verb == "loss") {
    double rate = 0.0;
    if (w.size() != 2 || !number(w[1], rate) || rate < 0.0 || rate > 1.0) {
      reply = error(line, "loss needs one number in [0, 1] (the chance each radio attempt is lost)");
      return true;
    }
    world.link().setLossRate(rate);
    reply = {{"event", "loss"}, {"loss_rate", rate}, {"t_s", rounded(world.nowS())}};
    return true;
  }
  if (verb != "fault" && verb != "fault-end") return false;
  const std::string usage = verb == "fault" ? "fault KIND [DURATION_S [VALUE]]" : "fault-end KIND";
  FaultKind kind{};
  if (w.size() < 2 || !parseFaultKind(w[1], kind)) {
    reply = error(line, usage + "; kinds: " + kinds());
    return true;
  }
  if (verb == "fault-end") {
    if (w.size() != 2) {
      reply = error(line, usage);
      return true;
    }
    const int ended = world.endFaults(kind);
    reply = {{"event", "fault_end"}, {"kind", w[1]}, {"ended", ended}, {"t_s", rounded(world.nowS())}};
    return true;
  }
  Fault f;
  f.kind = kind;
  if (w.size() > 4) {
    reply = error(line, usage);
    return true;
  }
  if (w.size() >= 3 && (!number(w[2], f.duration_s) || f.duration_s < 0.0 || f.duration_s > kMaxDurationS)) {
    reply = error(line, "DURATION_S must be a number of seconds in [0, 86400] (0: until fault-end)");
    return true;
  }
  const ValueRule rule = valueRule(kind);
  if (w.size() == 4) {
    if (rule.meaning == nullptr) {
      reply = error(line, w[1] + " takes no VALUE");
      return true;
    }
    if (!number(w[3], f.value) || f.value < rule.min || f.value > rule.max) {
      std::ostringstream why;
      why << "VALUE for " << w[1] << " is " << rule.meaning << ", a number in [" << rule.min << ", "
          << rule.max << "]";
      reply = error(line, why.str());
      return true;
    }
  }
  const FaultRecord& rec = world.injectFault(f);
  reply = {{"event", "fault"},           {"kind", w[1]},     {"at_s", rounded(rec.started_s)},
           {"duration_s", f.duration_s}, {"value", f.value}, {"ended", rec.ended_s >= 0.0}};
  return true;
}

ordered_json drillCatalog() {
  ordered_json out = ordered_json::array();
  for (int k = 0; k <= static_cast<int>(FaultKind::ProfilePowerCut); ++k) {
    const auto kind = static_cast<FaultKind>(k);
    const ValueRule rule = valueRule(kind);
    ordered_json value = nullptr;
    if (rule.meaning != nullptr) value = {{"meaning", rule.meaning}, {"min", rule.min}, {"max", rule.max}};
    const bool windowed = kind != FaultKind::EspaReset && kind != FaultKind::LoseSteps &&
                          kind != FaultKind::Retrieve && kind != FaultKind::ProfilePowerCut;
    out.push_back({{"kind", faultName(kind)}, {"windowed", windowed}, {"value", value}});
  }
  return out;
}

ordered_json truthEvent(const World& world) {
  const Plant& plant = world.plant();
  ordered_json ev = {{"event", "truth"}, {"t_s", rounded(world.nowS())}, {"go", world.goCount()}};
  if (world.lastGoS() >= 0.0) {
    ev["mission_t_s"] = rounded(world.nowS() - world.lastGoS());
  } else {
    ev["mission_t_s"] = nullptr;
  }
  ev["top_m"] = rounded(plant.topDepthM());
  ev["bottom_m"] = rounded(plant.bottomDepthM());
  ev["velocity_m_s"] = rounded(plant.velocityMS());
  ev["link_up"] = world.link().up();
  return ev;
}

}  // namespace fs::sim
