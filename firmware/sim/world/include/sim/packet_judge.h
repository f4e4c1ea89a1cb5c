// The MATE verdict on one hold as the judges would give it: 7 sequential judge packets of the profile
// (downloaded), 5 s apart, each inside the band on the depth the float REPORTED, and the TRUE
// depth of the same reference point (bottom for the deep hold, top for the shallow) inside the band
// at every packet and at every ground-truth sample between the first and the last packet. The hold
// error figures (RMS, max) are of the true depth over that window. When no run of packets passes,
// `failed` names the first check the best candidate failed.
// As the rules read (and the station's verdict, server/float_station/mate.py, judges): the packets
// count by their depth and time, not by the phase the float labelled them with, and the shallow hold
// is looked for after the deep one. tests/integration/test_one_verdict.py holds the two verdicts to
// the same answer on the same missions.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "sim/judge.h"
#include "sim/world.h"

namespace fs::sim {

// One downloaded record beside the ground truth at the same instant.
struct ReportedRecord {
  double sim_t_s;  // mission time_s mapped to simulated time
  int profile_id;
  double time_s;
  double depth_m;
  std::string ref;  // "top" or "bottom"
  std::string phase;
  std::string kind;
  double true_depth_m;  // ground truth in the same reference
  // The record's depth_top_m / depth_bottom_m (NaN when it carries only depth_m).
  double top_m = std::numeric_limits<double>::quiet_NaN();
  double bottom_m = std::numeric_limits<double>::quiet_NaN();
};

struct PacketHold {
  int profile = 0;
  bool deep = true;
  bool pass = false;
  int packets = 0;  // hold packets of the chosen run (7 when found)
  double first_s = -1.0;
  double last_s = -1.0;  // sim time of the last packet: the hold's end
  double rms_m = 0.0;    // true depth error over [first_s, last_s]
  double max_m = 0.0;
  double mean_m = 0.0;
  double bias_m = 0.0;  // mean of reported - true depth over the packets
  int samples = 0;
  std::string failed;  // empty on pass: "no_packets", "spacing", "reported_out_of_band",
                       // "true_out_of_band_at_packet", "true_out_of_band_between_packets"
};

// The hold phase labels of the firmware's sequencer (the contract's, lib/mission phaseLabel).
inline constexpr const char* kDeepHoldPhase = phase::kDeepHold;
inline constexpr const char* kShallowHoldPhase = phase::kShallowHold;

// The reported depth of the hold's reference point (bottom for deep, top for shallow): the record's
// own figure for it, else its depth_m converted with the float's length.
double reportedDepth(const ReportedRecord& r, bool bottom);

// `after_s`: only packets later than this (the deep hold's last packet, for the shallow hold).
PacketHold judgeHoldPackets(const std::vector<ReportedRecord>& records, const std::vector<TruthSample>& trace,
                            int profile, bool deep, const JudgeRules& rules, double after_s = -1e300);

}  // namespace fs::sim
