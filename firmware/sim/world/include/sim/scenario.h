// Scenarios: every SimParams field (and the headless run's settings) by dotted path, set from a JSON
// file (nlohmann-json) and from CLI flags. Unknown keys and wrong types are errors that name the key
// and what is valid, never silently ignored.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "sim/params.h"

namespace fs::sim {

struct RunParams {
  double go_at_s = 3.0;        // the virtual station first sends GO at this simulated time
  double go_retry_s = 2.0;     // and again while no GO_RECVD came back
  double status_poll_s = 5.0;  // STATUS polls while waiting for the float to come back with data
  double max_sim_s = 1800.0;   // give up (verdict fails) after this much simulated time
  bool download = true;        // send LISTENING once the float is back with data
  double download_timeout_s = 300.0;
  double settle_s = 5.0;  // keep running this long after the download ended
  // Command lines sent (each until its ACK or an ERR) before GO, e.g. "PARAMS 0.6 0.02 3.0". A bench
  // job (SYRINGE_SET, PID_HOLD, PID_STEP) is waited for until its log's "# done" (or "# aborted").
  std::vector<std::string> setup;
  // false: the run ends after the setup lines (a bench session such as the fitting test plan).
  bool go = true;
};

struct Scenario {
  SimParams sim;
  RunParams run;
  std::string name = "default";
};

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Applies a JSON document (text) on top of `sc`. Throws ScenarioError.
void applyScenarioJson(Scenario& sc, const std::string& json_text, const std::string& origin);
void loadScenarioFile(Scenario& sc, const std::string& path);
// "hull.mass_kg=4.71", "water.kind=salt", "pool.ice_enabled=false". Throws ScenarioError.
void applyOverride(Scenario& sc, const std::string& assignment);
// "link_drop@60:20", "lose_steps@90::500", "espa_reset@120" (kind@at_s[:duration_s[:value]]).
Fault parseFaultSpec(const std::string& spec);
// Every settable path with its current value, one per line (for --list-params).
std::string describeParams(const Scenario& sc);
// The effective scenario as JSON (written into the report so a run can be repeated).
std::string scenarioToJson(const Scenario& sc);

}  // namespace fs::sim
