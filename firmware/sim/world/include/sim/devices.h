// The simple hal devices of float-sim: byte consoles, ESPA's flash (a directory on disk) and NVS (a
// file), LEDs and the OTA portal.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "hal/console.h"
#include "hal/led.h"
#include "hal/ota.h"
#include "hal/storage.h"

namespace fs::sim {

// A serial port: the far side feeds bytes in and takes the app's output. While "closed" (a fault, or
// nobody attached) output is dropped and counted, as on a USB CDC port with no host.
class SimConsole : public hal::Console {
 public:
  size_t read(char* buf, size_t cap) override;
  void write(const char* data, size_t len) override;

  void feed(const char* data, size_t len);  // far side -> app
  std::string takeOutput();                 // app -> far side (drains)
  void setClosed(bool closed) { closed_ = closed; }
  // Sees everything the app writes (even while closed), for the World's own bookkeeping.
  void setTap(std::function<void(const char*, size_t)> tap) { tap_ = std::move(tap); }
  bool closed() const { return closed_; }
  void clearInput() { in_.clear(); }
  uint64_t bytesDropped() const { return dropped_; }  // both directions while closed
  uint64_t bytesOut() const { return out_total_; }

 private:
  std::deque<char> in_;
  std::string out_;
  std::function<void(const char*, size_t)> tap_;
  bool closed_ = false;
  uint64_t dropped_ = 0;
  uint64_t out_total_ = 0;
};

// LittleFS stand-in: "/mission/x.csv" lives at <root>/mission/x.csv. Appends are flushed before
// append() returns.
class DirFileStore : public hal::FileStore {
 public:
  explicit DirFileStore(std::string root);
  bool append(const char* path, const char* data, size_t len) override;
  size_t read(const char* path, size_t offset, char* buf, size_t cap) override;
  long size(const char* path) override;
  bool remove(const char* path) override;
  bool rename(const char* from, const char* to) override;
  std::string hostPath(const char* path) const;

 private:
  std::string root_;
};

// NVS stand-in: every key as hex in one JSON file, rewritten atomically (temp file + rename) on put.
class FileKeyValueStore : public hal::KeyValueStore {
 public:
  explicit FileKeyValueStore(std::string file);
  size_t get(const char* key, void* buf, size_t cap) override;
  bool put(const char* key, const void* data, size_t len) override;
  // The next put to a key starting with `prefix` loses power after `bytes` bytes: the key keeps them
  // over its old bytes beyond (a torn NVS write; all of them: the write completed just before), put
  // fails (unless whole), and takePowerCut() turns true once.
  void tearNextPut(const std::string& prefix, size_t bytes, bool armed = true);
  bool takePowerCut();
  const std::string& lastTear() const { return last_tear_; }

 private:
  bool save() const;
  bool armed_ = false;
  std::string tear_prefix_;
  size_t tear_bytes_ = 0;
  bool power_cut_ = false;
  std::string last_tear_;
  std::string file_;
  std::map<std::string, std::vector<uint8_t>> values_;
};

class SimRgbLed : public hal::RgbLed {
 public:
  void set(uint8_t r, uint8_t g, uint8_t b) override {
    r_ = r;
    g_ = g;
    b_ = b;
  }
  uint32_t rgb() const { return (uint32_t{r_} << 16) | (uint32_t{g_} << 8) | b_; }

 private:
  uint8_t r_ = 0, g_ = 0, b_ = 0;
};

class SimStatusLed : public hal::StatusLed {
 public:
  void set(bool on) override { on_ = on; }
  bool on() const { return on_; }

 private:
  bool on_ = false;
};

// The OTA window: while open the float's ESP-NOW is suspended (the callback switches the link
// endpoint off), as on the board.
class SimOtaPortal : public hal::OtaPortal {
 public:
  explicit SimOtaPortal(std::function<void(bool open)> on_change) : on_change_(std::move(on_change)) {}
  bool open(const char* log_path) override;
  void close() override;
  bool isOpen() const override { return open_; }
  void setStatusJson(const char* json) override { status_ = json ? json : ""; }
  void poll() override {}
  const std::string& statusJson() const { return status_; }
  int opens() const { return opens_; }

 private:
  std::function<void(bool)> on_change_;
  bool open_ = false;
  int opens_ = 0;
  std::string status_;
};

}  // namespace fs::sim
