// The real float-sim executable, as the station starts it: the ready line, ESPB on TCP and on the
// pty, clean exit on SIGTERM, and the headless `run` command.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

struct Child {
  pid_t pid = -1;
  int out = -1;  // its stdout
};

Child spawn(const std::vector<std::string>& args) {
  int pipefd[2];
  if (pipe(pipefd) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(pipefd[1], STDOUT_FILENO);
    close(pipefd[0]);
    close(pipefd[1]);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(pipefd[1]);
  return {pid, pipefd[0]};
}

// Reads one line from fd within `seconds` ("" on timeout).
std::string readLine(int fd, double seconds) {
  std::string line;
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 50) <= 0) continue;
    char c;
    if (read(fd, &c, 1) != 1) return line;
    if (c == '\n') return line;
    if (c != '\r') line.push_back(c);
  }
  return "";
}

std::string readLineStartingWith(int fd, const std::string& prefix, double seconds) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    const std::string l = readLine(fd, std::chrono::duration<double>(end - Clock::now()).count());
    if (l.rfind(prefix, 0) == 0 && !l.empty()) return l;
  }
  return "";
}

int waitExit(pid_t pid, double seconds) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    usleep(20000);
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return -2;
}

int connectTcp(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

const std::string kStatusPattern = " | AUTO_MODE_";

TEST(FloatSimProcess, ReadyLineThenEspbOnTcpAndPtyThenCleanExit) {
  Child c = spawn({FLOAT_SIM_BINARY, "--speed", "5", "--quiet"});
  ASSERT_GT(c.pid, 0);
  const std::string ready = readLine(c.out, 10.0);
  const nlohmann::json j = nlohmann::json::parse(ready, nullptr, false);
  ASSERT_TRUE(j.is_object()) << ready;
  EXPECT_EQ(j["event"], "ready");
  EXPECT_EQ(j["speed"], 5);
  EXPECT_EQ(ready.rfind("{\"event\":\"ready\",\"pty\":\"/dev/pts/", 0), 0u) << ready;
  const int port = j["tcp_port"].get<int>();
  ASSERT_GT(port, 0);

  // TCP, twice (a reconnect must work).
  for (int round = 0; round < 2; ++round) {
    const int s = connectTcp(port);
    ASSERT_GE(s, 0);
    ASSERT_EQ(write(s, "STATUS\n", 7), 7);
    std::string status;
    for (int i = 0; i < 50 && status.find(kStatusPattern) == std::string::npos; ++i)
      status = readLine(s, 1.0);
    EXPECT_NE(status.find(kStatusPattern), std::string::npos) << status;
    close(s);
  }

  // The pty.
  const int pty = open(j["pty"].get<std::string>().c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(pty, 0);
  termios tio{};
  tcgetattr(pty, &tio);
  cfmakeraw(&tio);
  tcsetattr(pty, TCSANOW, &tio);
  ASSERT_EQ(write(pty, "STATUS\n", 7), 7);
  std::string status;
  for (int i = 0; i < 20 && status.find(kStatusPattern) == std::string::npos; ++i)
    status = readLine(pty, 1.0);
  EXPECT_NE(status.find(kStatusPattern), std::string::npos) << status;
  ASSERT_EQ(write(pty, "NOPE\n", 5), 5);
  EXPECT_EQ(readLineStartingWith(pty, "ERR ", 5.0).rfind("ERR ", 0), 0u);  // the bridge's error line
  close(pty);

  kill(c.pid, SIGTERM);
  EXPECT_EQ(waitExit(c.pid, 5.0), 0);
  close(c.out);
}

TEST(FloatSimProcess, EspaBenchConsoleOnItsOwnTcpPort) {
  Child c = spawn({FLOAT_SIM_BINARY, "--speed", "20", "--espa-tcp-port", "0", "--quiet"});
  const nlohmann::json j = nlohmann::json::parse(readLine(c.out, 10.0), nullptr, false);
  ASSERT_TRUE(j.is_object() && j.contains("espa_tcp_port"));
  const int s = connectTcp(j["espa_tcp_port"].get<int>());
  ASSERT_GE(s, 0);
  // ESPA answers bench commands on its own serial once homing is done (~19 s simulated, ~1 s here).
  std::string reply;
  for (int attempt = 0; attempt < 10 && reply != "CHNG_PARMS_RECVD"; ++attempt) {
    ASSERT_EQ(write(s, "PARAMS 0.5 0.1 3.0\n", 19), 19);
    reply = readLineStartingWith(s, "CHNG_PARMS_RECVD", 1.0);
  }
  EXPECT_EQ(reply, "CHNG_PARMS_RECVD");
  close(s);
  kill(c.pid, SIGTERM);
  EXPECT_EQ(waitExit(c.pid, 5.0), 0);
  close(c.out);
}

TEST(FloatSimProcess, SerialCloseFaultDropsTheTcpClientUntilItEnds) {
  // At 10x: the fault runs from 10 to 20 s simulated = 1 to 2 s wall.
  Child c = spawn({FLOAT_SIM_BINARY, "--speed", "10", "--quiet", "--fault", "serial_close@10:10"});
  const nlohmann::json j = nlohmann::json::parse(readLine(c.out, 10.0), nullptr, false);
  ASSERT_TRUE(j.is_object());
  const int port = j["tcp_port"].get<int>();
  const int s = connectTcp(port);
  ASSERT_GE(s, 0);
  // The station's connection is closed by the far end when the port "goes away".
  bool closed = false;
  const auto end = Clock::now() + std::chrono::seconds(5);
  while (!closed && Clock::now() < end) {
    pollfd p{s, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    char buf[256];
    closed = recv(s, buf, sizeof buf, 0) == 0;
  }
  EXPECT_TRUE(closed);
  close(s);
  usleep(1500000);  // past the end of the fault
  const int again = connectTcp(port);
  ASSERT_GE(again, 0);
  ASSERT_EQ(write(again, "STATUS\n", 7), 7);
  std::string status;
  for (int i = 0; i < 50 && status.find(kStatusPattern) == std::string::npos; ++i)
    status = readLine(again, 1.0);
  EXPECT_NE(status.find(kStatusPattern), std::string::npos) << status;
  close(again);
  kill(c.pid, SIGTERM);
  EXPECT_EQ(waitExit(c.pid, 5.0), 0);
  close(c.out);
}

TEST(FloatSimProcess, PrintProtocolIsTheCommandTable) {
  Child c = spawn({FLOAT_SIM_BINARY, "--print-protocol"});
  const std::string line = readLine(c.out, 5.0);
  EXPECT_EQ(waitExit(c.pid, 5.0), 0);
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
  ASSERT_TRUE(j.is_object()) << line;
  ASSERT_TRUE(j["commands"].is_array());
  EXPECT_EQ(j["commands"][0]["name"], "GO");
  EXPECT_EQ(j["commands"][0]["ack"], "GO_RECVD");
  close(c.out);
}

TEST(FloatSimProcess, BadArgumentsAreExplained) {
  Child c = spawn({FLOAT_SIM_BINARY, "--set", "hull.mas_kg=3"});
  EXPECT_EQ(waitExit(c.pid, 5.0), 2);
  close(c.out);
}

TEST(FloatSimProcess, HeadlessRunWritesReportAndCsv) {
  const std::string dir = "/tmp/sim-process-test-" + std::to_string(getpid());
  const std::string report = dir + "-report.json", csv = dir + "-truth.csv";
  Child c = spawn({FLOAT_SIM_BINARY, "run", "--scenario", std::string(FLOAT_SIM_SCENARIOS) + "/default.json",
                   "--go", "--quiet", "--set", "run.max_sim_s=120", "--report", report, "--csv", csv});
  EXPECT_EQ(waitExit(c.pid, 120.0), 0);
  close(c.out);
  std::ifstream in(report);
  std::stringstream ss;
  ss << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(ss.str(), nullptr, false);
  ASSERT_TRUE(j.is_object()) << ss.str();
  EXPECT_TRUE(j.contains("mission_time_s"));
  EXPECT_TRUE(j["verdict"].contains("pass"));
  EXPECT_TRUE(j["holds"].is_array());
  EXPECT_TRUE(j["timing"].contains("speed_factor"));  // measured, not asserted (benchmarks do that)
  std::ifstream c2(csv);
  std::string header;
  std::getline(c2, header);
  EXPECT_EQ(header.rfind("t_s,true_top_m,true_bottom_m", 0), 0u) << header;
  int rows = 0;
  for (std::string l; std::getline(c2, l);) ++rows;
  EXPECT_GT(rows, 1000);  // 10 Hz for 120 s
  std::remove(report.c_str());
  std::remove(csv.c_str());
}

}  // namespace
