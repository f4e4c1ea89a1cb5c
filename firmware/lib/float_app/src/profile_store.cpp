#include "profile_store.h"

#include <cstdio>
#include <cstring>

namespace fs::espa {
namespace {

template <typename T>
T readAt(const uint8_t* p, size_t at) {
  T v;
  std::memcpy(&v, p + at, sizeof v);
  return v;
}

template <typename T>
void writeAt(uint8_t* p, size_t at, T v) {
  std::memcpy(p + at, &v, sizeof v);
}

struct Slot {
  bool intact = false;  // whole, with a matching CRC
  uint16_t version = 0;
  uint16_t fields = 0;
  uint32_t seq = 0;
  uint32_t length = 0;
};

// A record that fails its CRC (a torn write, flash damage) is as if absent: the other slot counts.
Slot inspect(const uint8_t* rec, size_t n) {
  Slot s;
  if (n < kProfileHeaderBytes + 4 || readAt<uint32_t>(rec, 0) != kProfileMagic) return s;
  s.length = readAt<uint32_t>(rec, 12);
  if (s.length != n - kProfileHeaderBytes - 4) return s;
  if (readAt<uint32_t>(rec, n - 4) != crc32(rec, n - 4)) return s;
  s.intact = true;
  s.version = readAt<uint16_t>(rec, 4);
  s.fields = readAt<uint16_t>(rec, 6);
  s.seq = readAt<uint32_t>(rec, 8);
  return s;
}

}  // namespace

size_t ProfileStore::encode(const ProfileImage& img, uint32_t seq, uint16_t version, uint8_t* out) {
  writeAt<uint32_t>(out, 0, kProfileMagic);
  writeAt<uint16_t>(out, 4, version);
  writeAt<uint16_t>(out, 6, static_cast<uint16_t>(profile::kFieldCount));
  writeAt<uint32_t>(out, 8, seq);
  writeAt<uint32_t>(out, 12, static_cast<uint32_t>(kProfilePayloadBytes));
  std::memcpy(out + kProfileHeaderBytes, img.bytes, kProfilePayloadBytes);
  const size_t n = kProfileHeaderBytes + kProfilePayloadBytes;
  writeAt<uint32_t>(out, n, crc32(out, n));
  return n + 4;
}

ProfileLoad ProfileStore::load(ProfileImage& out, char* why, size_t cap) {
  // Room for a record of another version that is somewhat longer than ours.
  static constexpr size_t kCap = 2 * kProfileRecordBytes;
  uint8_t recs[2][kCap];
  Slot slots[2];
  for (int i = 0; i < 2; ++i) slots[i] = inspect(recs[i], kv_.get(kProfileSlots[i], recs[i], kCap));
  newest_ = -1;
  for (int i = 0; i < 2; ++i) {
    if (slots[i].intact && (newest_ < 0 || slots[i].seq > slots[newest_].seq)) newest_ = i;
  }
  if (newest_ < 0) return ProfileLoad::Missing;
  const Slot& s = slots[newest_];
  seq_ = s.seq;
  if (s.version != profile::kVersion || s.fields != profile::kFieldCount ||
      s.length != kProfilePayloadBytes) {
    std::snprintf(why, cap, "version %u with %u fields (this firmware reads version %u with %u)",
                  static_cast<unsigned>(s.version), static_cast<unsigned>(s.fields),
                  static_cast<unsigned>(profile::kVersion), static_cast<unsigned>(profile::kFieldCount));
    return ProfileLoad::Refused;
  }
  ProfileImage img;
  std::memcpy(img.bytes, recs[newest_] + kProfileHeaderBytes, kProfilePayloadBytes);
  char reason[160];
  if (!checkProfileImage(img, reason, sizeof reason)) {
    std::snprintf(why, cap, "%s", reason);
    return ProfileLoad::Refused;
  }
  out = img;
  return ProfileLoad::Stored;
}

bool ProfileStore::save(const ProfileImage& img) {
  uint8_t rec[kProfileRecordBytes];
  const size_t n = encode(img, seq_ + 1, profile::kVersion, rec);
  const int slot = newest_ == 0 ? 1 : 0;
  if (!kv_.put(kProfileSlots[slot], rec, n)) return false;
  newest_ = slot;
  ++seq_;
  return true;
}

}  // namespace fs::espa
