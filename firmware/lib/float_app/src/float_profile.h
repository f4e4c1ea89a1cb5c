// The float profile (contract float_profile, docs/float-profile.md): every setting that makes this
// float this float, as one image of values in the contract's order. The image is what ESPA stores
// (profile_store.h), hashes (CRC-32 of the canonical text, the station's float_profile.py does the
// same) and reports with CONFIG_GET. The live values stay where the code reads them (Settings and
// the cascade's parameters); capture/apply move them between the two.
#pragma once

#include <cstddef>
#include <cstdint>

#include "config.h"
#include "control/cascade_params.h"
#include "settings.h"

namespace fs::espa {

inline constexpr size_t kProfileTextBytes = 16;  // 15 characters and the NUL
constexpr size_t profileFieldBytes(profile::FieldType t) {
  return t == profile::FieldType::Text ? kProfileTextBytes : 4;
}
constexpr size_t profilePayloadBytes() {
  size_t n = 0;
  for (const profile::Field& f : profile::kFields) n += profileFieldBytes(f.type);
  return n;
}
inline constexpr size_t kProfilePayloadBytes = profilePayloadBytes();

struct ProfileImage {
  uint8_t bytes[kProfilePayloadBytes] = {};

  float f32(size_t field) const;
  int32_t i32(size_t field) const;
  // The text of a text field (always NUL-terminated: the last byte of its slot is never read).
  void text(size_t field, char* out, size_t cap) const;
  void setF32(size_t field, float v);
  void setI32(size_t field, int32_t v);
  void setText(size_t field, const char* v);
  // The field's value as a number (f32 / i32), for range checks and CONFIG_SET.
  double number(size_t field) const;
  bool operator==(const ProfileImage& o) const;
};

// Where the field's bytes start in the image.
size_t profileFieldOffset(size_t field);
// The field's index by name, or -1.
int findProfileField(const char* name);
// True when `field` is one CONFIG_SET may write: numeric and not one of PROFILE_SET's.
bool configSettable(size_t field);

// The live state as an image, and back. applyProfile expects a checked image.
ProfileImage captureProfile(const Settings& s, const control::CascadeParams& c);
void applyProfile(const ProfileImage& img, Settings& s, control::CascadeParams& c);
// The contract's defaults (the factory reset).
ProfileImage defaultProfileImage();

// The whole image, or nothing: every value in its range (NaN fails), texts in their charset and
// choices, the cascade table and the mission profile consistent. False with the first reason.
bool checkProfileImage(const ProfileImage& img, char* why, size_t cap);

// One line of the canonical text, "name=value\n" (f32 as %.9g, i32 as %d, text as is); its length.
size_t canonicalLine(const ProfileImage& img, size_t field, char* out, size_t cap);
// The value alone as JSON (f32 %.9g, i32 %d, text a JSON string).
size_t jsonValue(const ProfileImage& img, size_t field, char* out, size_t cap);
// CRC-32 (IEEE 802.3, zlib's) of the canonical text of every field in order.
uint32_t profileHash(const ProfileImage& img);
uint32_t crc32(const void* data, size_t len, uint32_t crc = 0);

}  // namespace fs::espa
