// Stand-in: arduino-esp32 LittleFS (libraries/LittleFS). begin() mounts the partition labelled
// "spiffs" by default.
#pragma once

#include "FS.h"

namespace fs {

class LittleFSFS : public FS {
 public:
  LittleFSFS();
  bool begin(bool formatOnFail = false, const char* basePath = "/littlefs", uint8_t maxOpenFiles = 10,
             const char* partitionLabel = "spiffs");
  bool format();
  size_t totalBytes();
  size_t usedBytes();
  void end();
};

}  // namespace fs

extern fs::LittleFSFS LittleFS;
