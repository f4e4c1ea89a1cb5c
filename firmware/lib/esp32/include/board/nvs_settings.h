// hal::KeyValueStore on NVS through Preferences (namespace "float").
#pragma once

#include <Preferences.h>

#include "hal/storage.h"

namespace fs::board {

class NvsSettings : public hal::KeyValueStore {
 public:
  bool begin();
  // NVS keys are at most 15 characters; longer keys are refused (put false, get 0).
  size_t get(const char* key, void* buf, size_t cap) override;
  bool put(const char* key, const void* data, size_t len) override;

 private:
  Preferences prefs_;
  bool open_ = false;
};

}  // namespace fs::board
