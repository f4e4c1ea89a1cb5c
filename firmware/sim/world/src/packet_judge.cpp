#include "sim/packet_judge.h"

#include <algorithm>
#include <cmath>

namespace fs::sim {

namespace {

// The truth sample at or just after t (the trace is in time order, every loop.truth_sample_s).
const TruthSample* truthAt(const std::vector<TruthSample>& trace, double t_s) {
  if (trace.empty()) return nullptr;
  auto it = std::lower_bound(trace.begin(), trace.end(), t_s,
                             [](const TruthSample& s, double t) { return s.t_s < t; });
  if (it == trace.end()) --it;
  return &*it;
}

// Checks one run of consecutive hold packets; fills `h` and returns its rank (higher = got further).
int checkRun(const std::vector<const ReportedRecord*>& run, const std::vector<TruthSample>& trace, bool deep,
             const JudgeRules& rules, PacketHold& h) {
  const double target = deep ? rules.deep_target_bottom_m : rules.shallow_target_top_m;
  h.packets = static_cast<int>(run.size());
  h.first_s = run.front()->sim_t_s;
  h.last_s = run.back()->sim_t_s;
  h.failed.clear();
  for (size_t i = 1; i < run.size(); ++i) {
    const double gap = run[i]->time_s - run[i - 1]->time_s;
    if (std::fabs(gap - rules.packet_period_s) > rules.packet_spacing_tolerance_s) {
      h.failed = "spacing";
      return 1;
    }
  }
  double bias = 0.0;
  for (const ReportedRecord* r : run) {
    const double reported = reportedDepth(*r, deep);
    if (!std::isfinite(reported) || std::fabs(reported - target) > rules.tolerance_m) {
      h.failed = "reported_out_of_band";
      return 2;
    }
    const TruthSample* s = truthAt(trace, r->sim_t_s);
    bias += reported - (s ? (deep ? s->bottom_m : s->top_m) : r->true_depth_m);
  }
  h.bias_m = bias / static_cast<double>(run.size());
  for (const ReportedRecord* r : run) {
    const TruthSample* s = truthAt(trace, r->sim_t_s);
    const double z = s ? (deep ? s->bottom_m : s->top_m) : r->true_depth_m;
    if (std::fabs(z - target) > rules.tolerance_m) {
      h.failed = "true_out_of_band_at_packet";
      return 3;
    }
  }
  double sum = 0.0, sq = 0.0, mx = 0.0;
  int n = 0;
  bool between_ok = true;
  for (const TruthSample& s : trace) {
    if (s.t_s < h.first_s || s.t_s > h.last_s) continue;
    const double e = (deep ? s.bottom_m : s.top_m) - target;
    sum += e;
    sq += e * e;
    mx = std::max(mx, std::fabs(e));
    ++n;
    if (std::fabs(e) > rules.tolerance_m) between_ok = false;
  }
  h.samples = n;
  h.mean_m = n ? sum / n : 0.0;
  h.rms_m = n ? std::sqrt(sq / n) : 0.0;
  h.max_m = mx;
  if (!between_ok) {
    h.failed = "true_out_of_band_between_packets";
    return 4;
  }
  return 5;
}

}  // namespace

double reportedDepth(const ReportedRecord& r, bool bottom) {
  const double own = bottom ? r.bottom_m : r.top_m;
  if (std::isfinite(own)) return own;
  if (r.ref == (bottom ? "bottom" : "top")) return r.depth_m;
  return bottom ? r.depth_m + config::FLOAT_LENGTH_M : r.depth_m - config::FLOAT_LENGTH_M;
}

PacketHold judgeHoldPackets(const std::vector<ReportedRecord>& records, const std::vector<TruthSample>& trace,
                            int profile, bool deep, const JudgeRules& rules, double after_s) {
  PacketHold best;
  best.profile = profile;
  best.deep = deep;
  best.failed = "no_packets";
  std::vector<const ReportedRecord*> hold;
  for (const ReportedRecord& r : records)
    if (r.kind == "judge" && r.profile_id == profile && r.sim_t_s > after_s) hold.push_back(&r);
  const size_t need = static_cast<size_t>(std::max(1, rules.packets_per_hold));
  if (hold.size() < need) {
    best.packets = static_cast<int>(hold.size());
    return best;
  }
  // Leaving the band restarts a hold, so look at every window of `need` packets; the last passing one
  // is the hold (the one that ended the phase), else the one that got furthest.
  int best_rank = 0;
  for (size_t i = 0; i + need <= hold.size(); ++i) {
    std::vector<const ReportedRecord*> run(hold.begin() + static_cast<long>(i),
                                           hold.begin() + static_cast<long>(i + need));
    PacketHold h;
    h.profile = profile;
    h.deep = deep;
    const int rank = checkRun(run, trace, deep, rules, h);
    if (rank >= best_rank) {
      best_rank = rank;
      best = h;
    }
  }
  best.pass = best.failed.empty();
  return best;
}

}  // namespace fs::sim
