#include "board/nvs_settings.h"

#include <cstring>

namespace fs::board {

namespace {
constexpr const char* kNamespace = "float";
constexpr size_t kMaxKeyLen = 15;  // NVS_KEY_NAME_MAX_SIZE - 1

bool validKey(const char* key) {
  const size_t n = key == nullptr ? 0 : std::strlen(key);
  return n > 0 && n <= kMaxKeyLen;
}
}  // namespace

bool NvsSettings::begin() {
  open_ = prefs_.begin(kNamespace, /*readOnly=*/false);
  return open_;
}

size_t NvsSettings::get(const char* key, void* buf, size_t cap) {
  // isKey() first: getBytesLength() logs an error for a missing key.
  if (!open_ || !validKey(key) || !prefs_.isKey(key)) return 0;
  const size_t stored = prefs_.getBytesLength(key);
  if (stored == 0 || stored > cap) return 0;
  return prefs_.getBytes(key, buf, cap);
}

bool NvsSettings::put(const char* key, const void* data, size_t len) {
  if (!open_ || !validKey(key) || len == 0) return false;
  return prefs_.putBytes(key, data, len) == len;
}

}  // namespace fs::board
