// float-sim entry point: interactive pool session (default), headless mission (`run`), or the
// protocol table.
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "cli.h"
#include "control/cascade_params.h"
#include "interactive.h"
#include "protocol/protocol_json.h"
#include "sim/mission_run.h"
#include "sim/power.h"

int main(int argc, char** argv) {
  using namespace fs::sim;
  const pid_t parent = getppid();  // before anything else: the window for a missed parent death
  CliOptions o;
  try {
    o = parseCli(argc, argv);
    o.parent_pid = parent;
  } catch (const ScenarioError& e) {
    std::cerr << "float-sim: " << e.what() << "\n";
    return 2;
  }
  switch (o.mode) {
    case CliOptions::Mode::Help:
      std::cout << usageText();
      return 0;
    case CliOptions::Mode::PrintProtocol:
      fs::protocol::writeProtocolJson(std::cout);
      std::cout << std::endl;
      return 0;
    case CliOptions::Mode::ListParams:
      std::cout << describeParams(o.scenario);
      return 0;
    case CliOptions::Mode::PrintPowerModel:
      // The mission speed ESPA flies with the default profile (Context::applyFloatConfig).
      std::cout << powerModelJson(o.scenario.sim,
                                  std::lround(static_cast<float>(fs::config::MOTOR_MAX_STEPS) /
                                              fs::control::CascadeParams{}.stroke_s))
                << std::endl;
      return 0;
    case CliOptions::Mode::Interactive:
      return runInteractive(o);
    case CliOptions::Mode::Run:
      break;
  }
  MissionOptions mo;
  mo.send_go = o.go;
  mo.data_dir = o.data_dir;
  if (!o.quiet) mo.log = [](const std::string& line) { std::cerr << line << "\n"; };
  const MissionResult r = runMission(o.scenario, mo);
  const std::string report = reportJson(r);
  if (o.report_path.empty()) {
    std::cout << report << std::endl;
  } else {
    std::ofstream out(o.report_path);
    if (!(out << report << "\n")) {
      std::cerr << "float-sim: cannot write the report to " << o.report_path << "\n";
      return 1;
    }
  }
  if (!o.serial_transcript.empty()) {
    std::ofstream out(o.serial_transcript);
    for (const StationLine& l : r.lines)
      out << std::fixed << std::setprecision(3) << l.t_s << '\t' << l.text << '\n';
    if (!out) {
      std::cerr << "float-sim: cannot write the serial transcript to " << o.serial_transcript << "\n";
      return 1;
    }
  }
  if (o.csv_path != "none") {
    std::string error;
    if (!writeTruthCsv(r, o.csv_path, error)) {
      std::cerr << "float-sim: " << error << "\n";
      return 1;
    }
    if (!o.quiet) std::cerr << "float-sim: ground truth CSV written to " << o.csv_path << "\n";
  }
  return 0;
}
