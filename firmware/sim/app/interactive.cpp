#include "interactive.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "serial_ports.h"
#include "sim/drill.h"
#include "sim/mission_run.h"
#include "sim/world.h"

namespace fs::sim {

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) {
  g_stop = 1;
}

// `parent` is the pid that started float-sim, read first thing in main: comparing with it (not with 1)
// works when the parent is PID 1 itself, as the station is in a container.
void installSignals(bool exit_with_parent, pid_t parent) {
  struct sigaction sa{};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  if (exit_with_parent) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) g_stop = 1;  // the parent died before prctl took effect
  }
}

using Clock = std::chrono::steady_clock;

// Test control on stdin (--control-stdin): whole lines, read without blocking the pool.
class StdinControl {
 public:
  explicit StdinControl(bool on) : on_(on) {
    if (on_) fcntl(STDIN_FILENO, F_SETFL, fcntl(STDIN_FILENO, F_GETFL) | O_NONBLOCK);
  }
  void addPollFd(std::vector<pollfd>& fds) const {
    if (on_) fds.push_back({STDIN_FILENO, POLLIN, 0});
  }
  // The next complete, non-empty command line, or empty.
  std::string next() {
    char buf[256];
    while (on_) {
      const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
      if (n <= 0) {
        if (n == 0) on_ = false;  // the controller went away; keep running as before
        break;
      }
      buf_.append(buf, static_cast<size_t>(n));
    }
    for (size_t nl; (nl = buf_.find('\n')) != std::string::npos;) {
      std::string line = buf_.substr(0, nl);
      buf_.erase(0, nl + 1);
      while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
      if (!line.empty()) return line;
    }
    return {};
  }

 private:
  bool on_;
  std::string buf_;
};

void printEvent(const nlohmann::ordered_json& ev) {
  std::cout << ev.dump() << std::endl;  // endl flushes: a controller waits for these lines
}

}  // namespace

int runInteractive(const CliOptions& o) {
  installSignals(o.exit_with_parent, o.parent_pid);
  bool temp_dir = false;
  std::string data_dir = o.data_dir;
  if (data_dir.empty()) {
    std::string tmpl = (std::filesystem::temp_directory_path() / "float-sim-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) {
      std::cerr << "float-sim: cannot create a temporary data directory\n";
      return 1;
    }
    data_dir = tmpl;
    temp_dir = true;
  }
  std::error_code ec;
  std::filesystem::create_directories(data_dir, ec);

  StationPort station;
  std::string error;
  TcpServer espa_tcp;
  const bool espa_port = o.espa_tcp_port >= 0;
  uint64_t unplugs = 0;
  const auto on_port_event = [&unplugs, &station](const std::string& event, const std::string& pty) {
    if (event == "unplugged") ++unplugs;
    nlohmann::ordered_json ev = {{"event", event}, {"pty", pty}};
    ev["unplugs"] = unplugs;
    ev["replugs"] = station.replugs();
    printEvent(ev);
  };
  station.setBaud(o.baud);
  if (!station.open(o.tcp_port, o.pty_link, o.serial_transcript, on_port_event, error) ||
      (espa_port && !espa_tcp.listen(o.espa_tcp_port, error))) {
    std::cerr << "float-sim: " << error << "\n";
    return 1;
  }

  // The station that started this float-sim passes a per-run secret in the environment (never in
  // argv, which any local user can read): only a connection that sends it first is ESPB's station.
  if (const char* secret = std::getenv("FLOAT_SIM_TCP_SECRET"); secret != nullptr && *secret != '\0') {
    station.requireTcpSecret(secret);
  }

  WorldOptions wo;
  wo.data_dir = data_dir;
  wo.record_trace = o.csv_given && o.csv_path != "none";
  wo.dry_bench = o.dry_bench;
  if (!o.quiet) wo.log = [](const std::string& line) { std::cerr << line << "\n"; };
  if (espa_port) wo.espa_console_sink = [&espa_tcp](const std::string& bytes) { espa_tcp.write(bytes); };
  World world(o.scenario.sim, wo);
  world.begin();

  nlohmann::ordered_json ready = {
      {"event", "ready"}, {"pty", station.ptyPath()}, {"tcp_port", station.tcpPort()}};
  if (o.speed == std::floor(o.speed)) {
    ready["speed"] = static_cast<long long>(o.speed);
  } else {
    ready["speed"] = o.speed;
  }
  ready["baud"] = o.baud;
  ready["data_dir"] = std::filesystem::absolute(data_dir).string();
  if (espa_port) ready["espa_tcp_port"] = espa_tcp.port();
  if (!o.pty_link.empty()) ready["pty_link"] = o.pty_link;
  if (o.control_stdin) ready["drills"] = drillCatalog();
  printEvent(ready);  // the station waits for this line

  StdinControl control(o.control_stdin);
  bool unplugged = false;  // by the controller (a serial_close fault closes the port by itself)
  bool new_name = false;
  auto wall0 = Clock::now();
  double sim0 = world.nowS();
  double speed = o.speed;
  bool lag_warned = false;
  double next_truth_s = 0.0;
  while (!g_stop) {
    std::vector<pollfd> fds;
    station.addPollFds(fds);
    control.addPollFd(fds);
    if (espa_port) espa_tcp.addPollFds(fds);
    ::poll(fds.data(), fds.size(), 1);

    SimConsole& port = world.stationPort();
    for (std::string cmd = control.next(); !cmd.empty(); cmd = control.next()) {
      if (cmd == "unplug" || cmd == "unplug keep-power") {
        unplugged = true;
        // ESPB runs on USB power: the cable out means ESPB off, unless a hub/battery keeps it up.
        if (cmd == "unplug") world.setEspbPowered(false);
      } else if (cmd == "replug" || cmd == "replug new") {
        if (unplugged) port.setClosed(false);
        unplugged = false;
        new_name = cmd == "replug new";
        world.setEspbPowered(true);
      } else if (cmd.rfind("speed ", 0) == 0) {
        char* end = nullptr;
        const double v = std::strtod(cmd.c_str() + 6, &end);
        if (*end != '\0' || !std::isfinite(v) || v < 0.01 || v > 100000.0) {
          std::cerr << "float-sim: control 'speed' needs a number in [0.01, 100000], got '" << cmd.substr(6)
                    << "'\n";
        } else {
          sim0 = world.nowS();  // from now on at the new pace
          wall0 = Clock::now();
          speed = v;
          printEvent({{"event", "speed"}, {"speed", v}});
        }
      } else if (nlohmann::ordered_json reply; applyDrill(world, cmd, reply)) {
        printEvent(reply);
      } else {
        const std::string valid =
            "unplug, unplug keep-power, replug, replug new, speed N, fault KIND [DURATION_S [VALUE]], "
            "fault-end KIND, loss RATE";
        std::cerr << "float-sim: unknown control command '" << cmd << "'; valid: " << valid << "\n";
        printEvent(
            {{"event", "control_error"}, {"command", cmd}, {"error", "unknown command; valid: " + valid}});
      }
    }
    if (unplugged) port.setClosed(true);  // ESPB's side sees no host, as with a scheduled serial_close
    const bool closed = port.closed();
    station.follow(closed, new_name);
    const std::string from_station = station.service(closed);
    port.feed(from_station.data(), from_station.size());
    if (espa_port) {
      const std::string to_espa = espa_tcp.service(true);
      world.espaConsole().feed(to_espa.data(), to_espa.size());
    }

    // Advance simulated time to the scaled wall clock, but come back for I/O every 20 ms.
    const auto slice_end = Clock::now() + std::chrono::milliseconds(20);
    const double target = sim0 + std::chrono::duration<double>(Clock::now() - wall0).count() * speed;
    while (world.nowS() < target && Clock::now() < slice_end) world.step();
    if (target - world.nowS() > 1.0) {
      if (!lag_warned && !o.quiet)
        std::cerr << "float-sim: the CPU cannot keep up with --speed " << speed
                  << "; running as fast as it can\n";
      lag_warned = true;
      sim0 -= target - world.nowS();  // do not try to catch up later in a burst
    }

    station.deliver(port.takeOutput());
    if (o.truth_every_s > 0.0 && world.nowS() >= next_truth_s) {
      printEvent(truthEvent(world));
      next_truth_s = world.nowS() + o.truth_every_s;
    }
  }
  if (!o.quiet)
    std::cerr << "float-sim: stopping at simulated t=" << world.nowS()
              << " s; ESPB's output waited for the line at most " << station.peakBacklog() << " bytes\n";
  int rc = 0;
  if (wo.record_trace) {
    MissionResult trace_only;
    trace_only.trace = world.trace();
    if (!writeTruthCsv(trace_only, o.csv_path, error)) {
      std::cerr << "float-sim: " << error << "\n";
      rc = 1;
    }
  }
  if (temp_dir) std::filesystem::remove_all(data_dir, ec);
  return rc;
}

}  // namespace fs::sim
