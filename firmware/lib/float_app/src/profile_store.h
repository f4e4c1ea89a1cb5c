// The float profile in the key-value store, written so that a power cut at any byte leaves the old
// profile or the new one, never a mix: two slots (fp_a, fp_b), each one whole record
//   magic "FPRF" u32 | version u16 | field count u16 | sequence u32 | payload length u32 | payload |
//   CRC-32 u32 of everything before it
// A write goes to the slot that does not hold the newest valid record, with the next sequence
// number; a load takes the valid record with the highest sequence. A record of another version,
// or one whose values fail the profile's checks, is refused whole (never half applied).
#pragma once

#include <cstddef>
#include <cstdint>

#include "float_profile.h"
#include "hal/storage.h"

namespace fs::espa {

inline constexpr uint32_t kProfileMagic = 0x46525046;  // "FPRF" little-endian
inline constexpr size_t kProfileHeaderBytes = 16;
inline constexpr size_t kProfileRecordBytes = kProfileHeaderBytes + kProfilePayloadBytes + 4;
inline constexpr const char* kProfileSlots[2] = {"fp_a", "fp_b"};

enum class ProfileLoad : uint8_t {
  Stored,   // a valid record
  Missing,  // no record in either slot
  Refused,  // the newest record is of another version or its values fail: `why` says which
};

class ProfileStore {
 public:
  explicit ProfileStore(hal::KeyValueStore& kv) : kv_(kv) {}

  ProfileLoad load(ProfileImage& out, char* why, size_t cap);
  bool save(const ProfileImage& img);
  uint32_t sequence() const { return seq_; }

  // The record's bytes (tests and float-sim's power-cut drill build them the same way).
  static size_t encode(const ProfileImage& img, uint32_t seq, uint16_t version, uint8_t* out);

 private:
  hal::KeyValueStore& kv_;
  uint32_t seq_ = 0;  // of the newest record seen (valid or refused)
  int newest_ = -1;   // its slot, -1: none
};

}  // namespace fs::espa
