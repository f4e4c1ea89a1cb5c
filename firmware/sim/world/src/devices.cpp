#include "sim/devices.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace fs::sim {

namespace fsys = std::filesystem;

size_t SimConsole::read(char* buf, size_t cap) {
  size_t n = 0;
  while (n < cap && !in_.empty()) {
    buf[n++] = in_.front();
    in_.pop_front();
  }
  return n;
}

void SimConsole::write(const char* data, size_t len) {
  if (tap_) tap_(data, len);
  if (closed_) {
    dropped_ += len;
    return;
  }
  out_.append(data, len);
  out_total_ += len;
}

void SimConsole::feed(const char* data, size_t len) {
  if (closed_) {
    dropped_ += len;
    return;
  }
  in_.insert(in_.end(), data, data + len);
}

std::string SimConsole::takeOutput() {
  std::string out;
  out.swap(out_);
  return out;
}

DirFileStore::DirFileStore(std::string root) : root_(std::move(root)) {
  std::error_code ec;
  fsys::create_directories(root_, ec);
}

std::string DirFileStore::hostPath(const char* path) const {
  std::string p = path ? path : "";
  while (!p.empty() && p.front() == '/') p.erase(p.begin());
  return (fsys::path(root_) / p).string();
}

bool DirFileStore::append(const char* path, const char* data, size_t len) {
  const std::string host = hostPath(path);
  std::error_code ec;
  fsys::create_directories(fsys::path(host).parent_path(), ec);
  FILE* f = std::fopen(host.c_str(), "ab");
  if (!f) return false;
  const bool ok = std::fwrite(data, 1, len, f) == len && std::fflush(f) == 0;
  return std::fclose(f) == 0 && ok;
}

size_t DirFileStore::read(const char* path, size_t offset, char* buf, size_t cap) {
  FILE* f = std::fopen(hostPath(path).c_str(), "rb");
  if (!f) return 0;
  size_t n = 0;
  if (std::fseek(f, static_cast<long>(offset), SEEK_SET) == 0) n = std::fread(buf, 1, cap, f);
  std::fclose(f);
  return n;
}

long DirFileStore::size(const char* path) {
  std::error_code ec;
  const auto s = fsys::file_size(hostPath(path), ec);
  return ec ? -1 : static_cast<long>(s);
}

bool DirFileStore::remove(const char* path) {
  std::error_code ec;
  return fsys::remove(hostPath(path), ec);
}

bool DirFileStore::rename(const char* from, const char* to) {
  std::error_code ec;
  const std::string dst = hostPath(to);
  fsys::create_directories(fsys::path(dst).parent_path(), ec);
  fsys::rename(hostPath(from), dst, ec);
  return !ec;
}

FileKeyValueStore::FileKeyValueStore(std::string file) : file_(std::move(file)) {
  std::ifstream in(file_);
  if (!in) return;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object()) return;
  for (const auto& [key, value] : j.items()) {
    if (!value.is_string()) continue;
    const std::string hex = value.get<std::string>();
    std::vector<uint8_t> bytes;
    for (size_t i = 0; i + 1 < hex.size(); i += 2)
      bytes.push_back(static_cast<uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
    values_[key] = bytes;
  }
}

size_t FileKeyValueStore::get(const char* key, void* buf, size_t cap) {
  const auto it = values_.find(key);
  if (it == values_.end() || it->second.size() > cap) return 0;
  std::copy(it->second.begin(), it->second.end(), static_cast<uint8_t*>(buf));
  return it->second.size();
}

void FileKeyValueStore::tearNextPut(const std::string& prefix, size_t bytes, bool armed) {
  armed_ = armed;
  tear_prefix_ = prefix;
  tear_bytes_ = bytes;
}

bool FileKeyValueStore::takePowerCut() {
  const bool cut = power_cut_;
  power_cut_ = false;
  return cut;
}

bool FileKeyValueStore::put(const char* key, const void* data, size_t len) {
  const auto* p = static_cast<const uint8_t*>(data);
  if (armed_ && std::string(key).rfind(tear_prefix_, 0) == 0 && tear_bytes_ <= len) {
    armed_ = false;
    std::vector<uint8_t> torn(p, p + tear_bytes_);
    const std::vector<uint8_t>& old = values_[key];
    for (size_t i = tear_bytes_; i < old.size() && i < len; ++i) torn.push_back(old[i]);
    values_[key] = torn;
    save();
    power_cut_ = true;
    last_tear_ =
        std::string(key) + ": " + std::to_string(tear_bytes_) + " of " + std::to_string(len) + " bytes";
    return tear_bytes_ == len;  // all of it: written, then the power goes
  }
  values_[key] = std::vector<uint8_t>(p, p + len);
  return save();
}

bool FileKeyValueStore::save() const {
  nlohmann::json j = nlohmann::json::object();
  static const char* kHex = "0123456789abcdef";
  for (const auto& [key, bytes] : values_) {
    std::string hex;
    for (uint8_t b : bytes) {
      hex.push_back(kHex[b >> 4]);
      hex.push_back(kHex[b & 15]);
    }
    j[key] = hex;
  }
  const std::string tmp = file_ + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) return false;
    out << j.dump(1) << "\n";
    if (!out.flush()) return false;
  }
  std::error_code ec;
  fsys::rename(tmp, file_, ec);
  return !ec;
}

bool SimOtaPortal::open(const char* /*log_path*/) {
  open_ = true;
  ++opens_;
  if (on_change_) on_change_(true);
  return true;
}

void SimOtaPortal::close() {
  if (!open_) return;
  open_ = false;
  if (on_change_) on_change_(false);
}

}  // namespace fs::sim
