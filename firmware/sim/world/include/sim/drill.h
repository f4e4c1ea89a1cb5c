// Fault drills and the ground-truth stream on float-sim's control channel (--control-stdin): the
// station's Simulator panel sends one line, float-sim answers with one JSON event on stdout.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "sim/world.h"

namespace fs::sim {

// Handles `fault KIND [DURATION_S [VALUE]]` (a fault that starts now; DURATION_S 0 = until ended),
// `fault-end KIND` and `loss RATE` (the radio's random loss per attempt, 0..1). Returns false when
// the line is none of these. `reply` is the event to print: {"event":"fault"|"fault_end"|"loss",...}
// or, for a bad line, {"event":"control_error","command":...,"error":"what was wrong and what is valid"}.
bool applyDrill(World& world, const std::string& line, nlohmann::ordered_json& reply);

// Every fault kind a drill can start, for the station's panel (in the ready line): [{"kind", "windowed"
// (it lasts a duration, else it is one event), "value": {"meaning","min","max"} or null}].
nlohmann::ordered_json drillCatalog();

// The truth now: {"event":"truth","t_s","go","mission_t_s","top_m","bottom_m","velocity_m_s",
// "link_up"}; mission_t_s counts from the last accepted GO (null before the first).
nlohmann::ordered_json truthEvent(const World& world);

}  // namespace fs::sim
