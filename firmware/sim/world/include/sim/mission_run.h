// Headless mission runner: one World, a VirtualStation on ESPB's serial port, run as fast as the CPU
// allows until the mission is flown and downloaded (or run.max_sim_s), then judged from ground truth
// and from the float's own downloaded data. This is the float_sim_world API a Monte-Carlo benchmark
// links against: build a Scenario, call runMission, read MissionResult.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "sim/judge.h"
#include "sim/packet_judge.h"
#include "sim/plant.h"
#include "sim/radio.h"
#include "sim/scenario.h"
#include "sim/station.h"
#include "sim/world.h"

namespace fs::sim {

struct MissionOptions {
  bool send_go = true;
  bool record_trace = true;  // keep TruthSample rows (for the CSV)
  std::string data_dir;      // ESPA flash + NVS; empty: a fresh temp dir, removed afterwards
  std::function<void(const std::string&)> log;  // event lines; empty: silent
};

struct RequirementResult {
  std::string name;
  bool pass = false;
  std::string detail;
};

struct PacketCounts {
  int live = 0;              // JSON packets received while the mission ran (pre-descent, live)
  int downloaded = 0;        // unique records received by LISTENING (by seq)
  int judge = 0;             // of those, kind "judge" (the 5-s packets)
  int duplicates = 0;        // repeated seq in the download
  int flash_rows = 0;        // rows in ESPA's flash CSV at the end (the float's own log)
  int flash_replayable = 0;  // of those, the ones LISTENING replays (every kind but "sample")
  int torn_rows = 0;         // rows cut short by a power loss and sealed (never replayed)
  bool pre_descent = false;
  bool stop_data = false;
};

struct MissionResult {
  std::string scenario_json;
  uint64_t seed = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double go_accepted_s = -1.0;
  double back_with_data_s = -1.0;
  double download_done_s = -1.0;
  double mission_time_s = -1.0;
  double mission_start_s = -1.0;  // sim time of the firmware's mission clock zero
  std::string gave_up;
  std::vector<std::string> setup_replies;  // "PARAMS 0.6 0.02 3 -> CHNG_PARMS_RECVD"
  std::vector<HoldResult> holds;           // truth-only: the first 30 s in band of each leg (diagnostic)
  std::vector<PacketHold> packet_holds;    // the verdict's holds: the float's packets, checked on truth
  double holds_done_s = -1.0;              // sim time of the last packet of the last hold
  double hold_mission_time_s = -1.0;       // GO accepted -> holds_done_s
  double depth_bias_m = 0.0;               // mean reported - true depth over all hold packets
  int surface_breaches = 0;                // truth samples runs with the top at or above the waterline
  int ice_contacts = 0;                    // from the first dive until the last packet of the last hold
  std::vector<ProfileResult> profiles;
  std::vector<ContactEvent> contacts;
  std::vector<FaultRecord> faults;
  LinkStats link;
  int espa_boots = 0;
  int64_t final_step_error = 0;  // believed - true piston position at the end, steps
  int64_t missed_steps = 0;      // driver disabled, overspeed or random misses (not injected)
  int64_t blocked_steps = 0;     // pushed against a hard stop
  PacketCounts packets;
  std::vector<RequirementResult> requirements;
  bool pass = false;
  std::vector<TruthSample> trace;
  std::vector<StationLine> lines;
  std::vector<ReportedRecord> reported;
};

MissionResult runMission(const Scenario& scenario, const MissionOptions& options);

// The JSON report. With timing=false the wall-clock fields are left out, so two runs with the same
// scenario and seed produce identical text.
std::string reportJson(const MissionResult& result, bool timing = true);
// Ground truth beside the float's view, one row per truth sample; the downloaded records are written
// on the row nearest their time. Returns false with `error` set when the file cannot be written.
bool writeTruthCsv(const MissionResult& result, const std::string& path, std::string& error);

}  // namespace fs::sim
