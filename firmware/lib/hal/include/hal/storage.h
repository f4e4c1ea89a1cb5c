// Files (LittleFS on the board, a directory in float-sim) and a small key-value store (NVS).
#pragma once

#include <cstddef>
#include <cstdint>

namespace fs::hal {

class FileStore {
 public:
  virtual ~FileStore() = default;
  // Appends and commits (durable when it returns true). Creates the file and its parent directory.
  virtual bool append(const char* path, const char* data, size_t len) = 0;
  // Reads up to `cap` bytes from `offset`; returns the count, 0 at the end or when missing.
  virtual size_t read(const char* path, size_t offset, char* buf, size_t cap) = 0;
  virtual long size(const char* path) = 0;  // -1 when missing
  virtual bool remove(const char* path) = 0;
  virtual bool rename(const char* from, const char* to) = 0;  // atomic replace of `to`
};

class KeyValueStore {
 public:
  virtual ~KeyValueStore() = default;
  // Returns the stored length (0 when missing or larger than `cap`).
  virtual size_t get(const char* key, void* buf, size_t cap) = 0;
  virtual bool put(const char* key, const void* data, size_t len) = 0;
};

}  // namespace fs::hal
