#include "cli.h"

#include <cmath>
#include <cstdlib>
#include <string>

namespace fs::sim {

const char* usageText() {
  return R"(float-sim: the Float Station firmware (ESPA + ESPB) on a simulated float, pool, ice sheet and radio.

Interactive (the station's embedded default):
  float-sim [--speed N] [--tcp-port P] [--espa-tcp-port Q] [--data-dir DIR] [--exit-with-parent]
            [--baud B | --unpaced] [--pty-link PATH] [--serial-transcript FILE] [--control-stdin]
            [--truth-every S] [scenario options]
    ESPB's USB serial appears as a pseudo-terminal and on TCP 127.0.0.1:P (pyserial
    socket://127.0.0.1:P). Prints one JSON line on stdout when ready:
    {"event":"ready","pty":"/dev/pts/N","tcp_port":P,"speed":N,"baud":B,"data_dir":"..."}; logs go
    to stderr. The line is paced as a UART at B baud, 8N1 (10 bits a byte), both ways, in wall-clock
    time whatever --speed is (default 115200, ESPB's rate; 300..4000000); --unpaced (or --baud 0)
    moves bytes as fast as the CPU does. --exit-with-parent stops float-sim when the process that
    started it dies.
    --espa-tcp-port Q also serves ESPA's own USB serial (bench commands such as PARAMS) on
    127.0.0.1:Q (0 = any free port; the ready line then carries "espa_tcp_port").
    --csv FILE writes the ground-truth trace (10 Hz) to FILE when it exits.
    --dry-bench keeps the float on the bench, out of the pool, even after GO: the HIL rehearsal
    (type SIM_ON on ESPA's console, --espa-tcp-port, and its own plant flies the mission).
    --pty-link PATH keeps a symlink PATH to the current pty (as udev's /dev/serial/by-id does);
    it is removed while the port is unplugged. --serial-transcript FILE writes every line of ESPB's
    output that the station read off the port. --control-stdin takes lines on stdin: `unplug`
    (the pty hangs up, TCP clients are dropped, and ESPB, powered by USB, is off until the replug,
    when it boots afresh; `unplug keep-power` keeps it running), `replug` (a new pty, under the same
    /dev/pts name if the kernel gives it again), `replug new` (under a new name), each printing
    {"event":"unplugged"|"replugged","pty":...} on stdout, and `speed N` (a new pace from now on).
    Fault drills on the same channel, each answered by one JSON line on stdout: `fault KIND
    [DURATION_S [VALUE]]` starts a fault now (kinds and VALUE as for --fault; DURATION_S 0 or left
    out: until `fault-end KIND`), `loss RATE` sets the radio's random loss per attempt (0..1); a bad
    line gets {"event":"control_error","command":...,"error":...}.
    --truth-every S prints the ground truth every S simulated seconds:
    {"event":"truth","t_s":...,"go":N,"mission_t_s":...,"top_m":...,"bottom_m":...,...}, where
    mission_t_s counts from the last GO the float accepted (null before any).
    A serial_close fault unplugs the port the same way.
Headless mission:
  float-sim run [--scenario FILE] [--go] [--report FILE] [--csv FILE|none] [--serial-transcript FILE]
          [scenario options]
    Flies as fast as the CPU allows, prints the JSON report (or writes it to FILE) and writes the
    ground-truth CSV (default ./float-sim-truth.csv). --go sends run.setup's lines, then GO (none
    with run.go=false: a bench session). --serial-transcript FILE writes every line ESPB sent, each
    as "<simulated s>\t<line>".
Other:
  float-sim --print-protocol     the command table as JSON
  float-sim --list-params        every scenario parameter with its value
  float-sim --print-power-model  the current model's POWER_TEST figures at the default mission speed
                                 (JSON; docs/power.md), for the scenario options given
Scenario options (later ones win):
  --scenario FILE                JSON scenario (see firmware/sim/scenarios/)
  --seed N                       random seed (same seed, same run, bit for bit)
  --set PATH=VALUE               any parameter, e.g. --set hull.air_volume_m3=5e-6
  --fault KIND@AT_S[:DURATION_S[:VALUE]]
                                 kinds: link_drop, serial_close, espa_reset (VALUE bytes torn
                                 off the log's last row), pressure_stick,
                                 lose_steps (VALUE steps), battery_sag (VALUE volts),
                                 pressure_invalid (Bar02 reads fail), tof_dropout (TOF reads fail),
                                 retrieve (the ROV lifts the float to the surface and holds it)
  --quiet                        no event log on stderr
)";
}

namespace {

std::string need(int argc, char** argv, int& i) {
  const std::string flag = argv[i];
  if (i + 1 >= argc) throw ScenarioError(flag + " needs a value (see --help)");
  return argv[++i];
}

double number(const std::string& flag, const std::string& text, double lo, double hi) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi)
    throw ScenarioError(flag + " '" + text + "': expected a number in [" + std::to_string(lo) + ", " +
                        std::to_string(hi) + "]");
  return v;
}

}  // namespace

CliOptions parseCli(int argc, char** argv) {
  CliOptions o;
  int i = 1;
  if (argc > 1 && std::string(argv[1]) == "run") {
    o.mode = CliOptions::Mode::Run;
    i = 2;
  }
  for (; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      o.mode = CliOptions::Mode::Help;
    } else if (a == "--print-protocol") {
      o.mode = CliOptions::Mode::PrintProtocol;
    } else if (a == "--list-params") {
      o.mode = CliOptions::Mode::ListParams;
    } else if (a == "--print-power-model") {
      o.mode = CliOptions::Mode::PrintPowerModel;
    } else if (a == "--scenario") {
      loadScenarioFile(o.scenario, need(argc, argv, i));
    } else if (a == "--seed") {
      const std::string v = need(argc, argv, i);
      char* end = nullptr;
      const unsigned long long seed = std::strtoull(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || v[0] == '-')
        throw ScenarioError("--seed '" + v + "': expected a non-negative integer");
      o.scenario.sim.seed = seed;
    } else if (a == "--set") {
      applyOverride(o.scenario, need(argc, argv, i));
    } else if (a == "--fault") {
      o.scenario.sim.faults.push_back(parseFaultSpec(need(argc, argv, i)));
    } else if (a == "--data-dir") {
      o.data_dir = need(argc, argv, i);
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (a == "--speed" && o.mode != CliOptions::Mode::Run) {
      o.speed = number(a, need(argc, argv, i), 0.01, 100000.0);
    } else if (a == "--tcp-port" && o.mode != CliOptions::Mode::Run) {
      o.tcp_port = static_cast<int>(number(a, need(argc, argv, i), 0, 65535));
    } else if (a == "--espa-tcp-port" && o.mode != CliOptions::Mode::Run) {
      o.espa_tcp_port = static_cast<int>(number(a, need(argc, argv, i), 0, 65535));
    } else if (a == "--baud" && o.mode != CliOptions::Mode::Run) {
      const std::string text = need(argc, argv, i);
      const double baud = number(a, text, 0, 4000000);
      if (baud != std::floor(baud) || (baud > 0 && baud < 300))
        throw ScenarioError("--baud '" + text + "': expected an integer in [300, 4000000] (or 0: unpaced)");
      o.baud = static_cast<uint32_t>(baud);
    } else if (a == "--unpaced" && o.mode != CliOptions::Mode::Run) {
      o.baud = 0;
    } else if (a == "--exit-with-parent" && o.mode != CliOptions::Mode::Run) {
      o.exit_with_parent = true;
    } else if (a == "--dry-bench" && o.mode != CliOptions::Mode::Run) {
      o.dry_bench = true;
    } else if (a == "--pty-link" && o.mode != CliOptions::Mode::Run) {
      o.pty_link = need(argc, argv, i);
    } else if (a == "--serial-transcript") {
      o.serial_transcript = need(argc, argv, i);
    } else if (a == "--truth-every" && o.mode != CliOptions::Mode::Run) {
      o.truth_every_s = number(a, need(argc, argv, i), 0.0, 3600.0);
    } else if (a == "--control-stdin" && o.mode != CliOptions::Mode::Run) {
      o.control_stdin = true;
    } else if (a == "--go" && o.mode == CliOptions::Mode::Run) {
      o.go = true;
    } else if (a == "--report" && o.mode == CliOptions::Mode::Run) {
      o.report_path = need(argc, argv, i);
    } else if (a == "--csv") {
      o.csv_path = need(argc, argv, i);
      o.csv_given = true;
    } else {
      throw ScenarioError("unknown or misplaced argument '" + a + "' (see float-sim --help)");
    }
  }
  return o;
}

}  // namespace fs::sim
