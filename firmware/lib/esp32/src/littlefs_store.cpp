#include "board/littlefs_store.h"

#include <FS.h>
#include <LittleFS.h>

namespace fs::board {

bool LittleFsStore::begin() {
  mounted_ = LittleFS.begin(/*formatOnFail=*/true);
  return mounted_;
}

bool LittleFsStore::append(const char* path, const char* data, size_t len) {
  if (!mounted_) return false;
  File f = LittleFS.open(path, FILE_APPEND, /*create=*/true);
  if (!f) return false;
  const size_t written = f.write(reinterpret_cast<const uint8_t*>(data), len);
  f.flush();
  f.close();
  return written == len;
}

size_t LittleFsStore::read(const char* path, size_t offset, char* buf, size_t cap) {
  // exists() first: core 2.x logs an error for every open of a missing file.
  if (!mounted_ || cap == 0 || !LittleFS.exists(path)) return 0;
  File f = LittleFS.open(path, FILE_READ);
  if (!f) return 0;
  size_t n = 0;
  if (offset < f.size() && f.seek(static_cast<uint32_t>(offset), SeekSet)) {
    n = f.read(reinterpret_cast<uint8_t*>(buf), cap);
  }
  f.close();
  return n;
}

long LittleFsStore::size(const char* path) {
  if (!mounted_ || !LittleFS.exists(path)) return -1;
  File f = LittleFS.open(path, FILE_READ);
  if (!f) return -1;
  const long n = static_cast<long>(f.size());
  f.close();
  return n;
}

bool LittleFsStore::remove(const char* path) {
  if (!mounted_) return false;
  return !LittleFS.exists(path) || LittleFS.remove(path);
}

bool LittleFsStore::rename(const char* from, const char* to) {
  return mounted_ && LittleFS.exists(from) && LittleFS.rename(from, to);
}

}  // namespace fs::board
