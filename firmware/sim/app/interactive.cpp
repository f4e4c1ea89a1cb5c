#include "interactive.h"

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
#include "sim/mission_run.h"
#include "sim/world.h"

namespace fs::sim {

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) {
  g_stop = 1;
}

void installSignals(bool exit_with_parent) {
  struct sigaction sa{};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  if (exit_with_parent) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() == 1) g_stop = 1;  // the parent died before prctl took effect
  }
}

using Clock = std::chrono::steady_clock;

}  // namespace

int runInteractive(const CliOptions& o) {
  installSignals(o.exit_with_parent);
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

  PtyPort pty;
  TcpServer tcp;
  std::string error;
  TcpServer espa_tcp;
  const bool espa_port = o.espa_tcp_port >= 0;
  if (!pty.open(error) || !tcp.listen(o.tcp_port, error) ||
      (espa_port && !espa_tcp.listen(o.espa_tcp_port, error))) {
    std::cerr << "float-sim: " << error << "\n";
    return 1;
  }

  WorldOptions wo;
  wo.data_dir = data_dir;
  wo.record_trace = o.csv_given && o.csv_path != "none";
  if (!o.quiet) wo.log = [](const std::string& line) { std::cerr << line << "\n"; };
  if (espa_port) wo.espa_console_sink = [&espa_tcp](const std::string& bytes) { espa_tcp.write(bytes); };
  World world(o.scenario.sim, wo);
  world.begin();

  nlohmann::ordered_json ready = {{"event", "ready"}, {"pty", pty.path()}, {"tcp_port", tcp.port()}};
  if (o.speed == std::floor(o.speed)) {
    ready["speed"] = static_cast<long long>(o.speed);
  } else {
    ready["speed"] = o.speed;
  }
  ready["data_dir"] = std::filesystem::absolute(data_dir).string();
  if (espa_port) ready["espa_tcp_port"] = espa_tcp.port();
  std::cout << ready.dump() << std::endl;  // endl flushes: the station waits for this line

  const auto wall0 = Clock::now();
  double sim0 = world.nowS();
  bool lag_warned = false;
  bool was_closed = false;
  while (!g_stop) {
    std::vector<pollfd> fds;
    tcp.addPollFds(fds);
    if (espa_port) espa_tcp.addPollFds(fds);
    ::poll(fds.data(), fds.size(), 1);

    SimConsole& port = world.stationPort();
    const bool closed = port.closed();  // serial_close fault: the station's port goes away
    if (closed && !was_closed) tcp.dropClients();
    was_closed = closed;
    const std::string from_tcp = tcp.service(!closed);
    const bool pty_client = pty.clientAttached();
    const std::string from_pty = pty_client ? pty.read() : std::string();
    port.feed(from_tcp.data(), from_tcp.size());
    port.feed(from_pty.data(), from_pty.size());
    if (espa_port) {
      const std::string to_espa = espa_tcp.service(true);
      world.espaConsole().feed(to_espa.data(), to_espa.size());
    }

    // Advance simulated time to the scaled wall clock, but come back for I/O every 20 ms.
    const auto slice_end = Clock::now() + std::chrono::milliseconds(20);
    const double target = sim0 + std::chrono::duration<double>(Clock::now() - wall0).count() * o.speed;
    while (world.nowS() < target && Clock::now() < slice_end) world.step();
    if (target - world.nowS() > 1.0) {
      if (!lag_warned && !o.quiet)
        std::cerr << "float-sim: the CPU cannot keep up with --speed " << o.speed
                  << "; running as fast as it can\n";
      lag_warned = true;
      sim0 -= target - world.nowS();  // do not try to catch up later in a burst
    }

    const std::string out = port.takeOutput();
    if (!out.empty()) {
      tcp.write(out);
      if (pty_client) pty.write(out);
    }
  }
  if (!o.quiet) std::cerr << "float-sim: stopping at simulated t=" << world.nowS() << " s\n";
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
