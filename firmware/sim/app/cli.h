// float-sim's command line.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <string>

#include "sim/scenario.h"

namespace fs::sim {

struct CliOptions {
  enum class Mode {
    Interactive,
    Run,
    PrintProtocol,
    ListParams,
    PrintPowerModel,
    Help
  } mode = Mode::Interactive;
  Scenario scenario;
  // interactive
  double speed = 1.0;
  int tcp_port = 0;
  uint32_t baud = 115200;  // ESPB's USB serial pace (8N1); 0 = unpaced (--unpaced)
  int espa_tcp_port = -1;  // >= 0: ESPA's own USB serial (bench commands) on TCP too
  bool exit_with_parent = false;
  pid_t parent_pid = 0;           // getppid() at start (main sets it): --exit-with-parent compares with it
  std::string pty_link;           // non-empty: a symlink to the current pty, like /dev/serial/by-id
  std::string serial_transcript;  // non-empty: every line of ESPB's output the station read
  bool control_stdin = false;     // stdin lines unplug / replug / replug new
  bool dry_bench = false;         // the float stays on the bench (HIL: ESPA's SIM_ON flies its pool)
  double truth_every_s = 0.0;     // > 0: a ground-truth JSON line on stdout every so many simulated s
  // both
  std::string data_dir;
  bool quiet = false;
  // run
  bool go = false;
  std::string report_path;                       // empty: stdout
  std::string csv_path = "float-sim-truth.csv";  // run: always (unless "none"); interactive: only if given
  bool csv_given = false;
};

// Throws ScenarioError with a message naming the bad argument and what is valid.
CliOptions parseCli(int argc, char** argv);
const char* usageText();

}  // namespace fs::sim
