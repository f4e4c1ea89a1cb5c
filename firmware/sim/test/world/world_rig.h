// The set-up the World tests share: a World in a fresh data directory (removed afterwards), and
// ESPB's USB lines read the way the station reads them (CR LF stripped).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "sim/world.h"

namespace fs::sim::test {

inline std::string freshDir(const char* name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   (std::string("sim-test-") + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

class WorldRig {
 public:
  // `name` names the data directory; options.data_dir is set to it. The World has begun.
  explicit WorldRig(const char* name, const SimParams& params = SimParams{}, WorldOptions options = {})
      : dir_(freshDir(name)) {
    options.data_dir = dir_;
    world_ = std::make_unique<World>(params, std::move(options));
    world_->begin();
  }
  ~WorldRig() {
    world_.reset();
    std::filesystem::remove_all(dir_);
  }
  WorldRig(const WorldRig&) = delete;
  WorldRig& operator=(const WorldRig&) = delete;

  World& world() { return *world_; }
  const std::string& dir() const { return dir_; }

  void send(const std::string& line) {
    const std::string bytes = line + "\n";
    world_->stationPort().feed(bytes.data(), bytes.size());
  }

  // Steps until ESPB prints a line starting with `prefix` ("" = any line) or `seconds` pass; that
  // line, or "" when none came. Every line read is appended to seen().
  std::string waitLine(const std::string& prefix, double seconds) {
    const double end = world_->nowS() + seconds;
    while (world_->nowS() < end) {
      world_->step();
      buf_ += world_->stationPort().takeOutput();
      for (size_t nl; (nl = buf_.find('\n')) != std::string::npos;) {
        std::string l = buf_.substr(0, nl);
        buf_.erase(0, nl + 1);
        if (!l.empty() && l.back() == '\r') l.pop_back();
        seen_ += l + "\n";
        if (l.rfind(prefix, 0) == 0) return l;
      }
    }
    return "";
  }

  // Sends `line` to ESPB and returns the first reply starting with `prefix` within `seconds`
  // (output printed before the line is not a reply).
  std::string ask(const std::string& line, const std::string& prefix, double seconds) {
    world_->stationPort().takeOutput();
    buf_.clear();
    send(line);
    return waitLine(prefix, seconds);
  }

  // Sends STATUS and returns ESPB's five-field reply, skipping the lines printed meanwhile (the float's
  // signals and log lines, e.g. the boot homing's repeated SIG job), or "" when none came.
  std::string askStatus(double seconds) {
    world_->stationPort().takeOutput();
    buf_.clear();
    send("STATUS");
    const double end = world_->nowS() + seconds;
    while (world_->nowS() < end) {
      const std::string l = waitLine("", end - world_->nowS());
      if (l.empty()) break;
      if (l.find(" | AUTO_MODE_") != std::string::npos) return l;
    }
    return "";
  }

  std::string& seen() { return seen_; }

 private:
  std::string dir_;
  std::unique_ptr<World> world_;
  std::string buf_;
  std::string seen_;
};

}  // namespace fs::sim::test
