// hal::FileStore on LittleFS (the partition labelled "spiffs" in default.csv).
#pragma once

#include "hal/storage.h"

namespace fs::board {

class LittleFsStore : public hal::FileStore {
 public:
  // Mounts; formats on the very first boot (an unformatted partition), which takes seconds.
  bool begin();
  bool mounted() const { return mounted_; }

  // Open, write, flush (a littlefs commit: durable at return), close. One commit per call, so the
  // core batches rows. Parent directories are created.
  bool append(const char* path, const char* data, size_t len) override;
  size_t read(const char* path, size_t offset, char* buf, size_t cap) override;
  long size(const char* path) override;
  bool remove(const char* path) override;  // true when the file no longer exists
  // lfs_rename replaces `to` atomically. Both files must be closed (EBUSY otherwise); this adapter
  // never keeps a file open between calls.
  bool rename(const char* from, const char* to) override;

 private:
  bool mounted_ = false;
};

}  // namespace fs::board
