#include "float_profile.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "protocol/safe_text.h"

namespace fs::espa {
namespace {

using profile::FieldType;
using profile::kFieldCount;
using profile::kFields;

// The MissionProfile member behind "PROFILE_SET.<param>", or nullptr.
float MissionProfile::* missionMember(const char* param) {
  struct Entry {
    const char* name;
    float MissionProfile::* member;
  };
  static constexpr Entry kMembers[] = {
      {"deep_bottom_m", &MissionProfile::deep_bottom_m},
      {"shallow_top_m", &MissionProfile::shallow_top_m},
      {"tolerance_m", &MissionProfile::tolerance_m},
      {"hold_s", &MissionProfile::hold_s},
      {"descent_timeout_s", &MissionProfile::descent_timeout_s},
      {"ascent_timeout_s", &MissionProfile::ascent_timeout_s},
  };
  for (const Entry& e : kMembers) {
    if (std::strcmp(e.name, param) == 0) return e.member;
  }
  return nullptr;
}

bool setBy(size_t field, const char* command) {
  return std::strcmp(kFields[field].set_by, command) == 0;
}

// The Settings member of a float field that is neither the cascade's nor PROFILE_SET's.
float* settingsFloat(Settings& s, size_t field) {
  const char* name = kFields[field].name;
  if (std::strcmp(name, "surface_offset_m") == 0) return &s.surface_offset_m;
  if (std::strcmp(name, "hull_diameter_m") == 0) return &s.hull_diameter_m;
  if (std::strcmp(name, "syringe_ml") == 0) return &s.syringe_ml;
  return nullptr;
}

// Moves every field between the image and the live state (to_image: capture; else apply).
void transfer(ProfileImage& img, Settings& s, control::CascadeParams& c, bool to_image) {
  for (size_t i = 0; i < kFieldCount; ++i) {
    const profile::Field& f = kFields[i];
    char* text = nullptr;
    if (std::strcmp(f.name, "company") == 0) text = s.company;
    if (std::strcmp(f.name, "controller") == 0) text = s.controller;
    if (text != nullptr) {
      if (to_image) {
        img.setText(i, text);
      } else {
        img.text(i, text, kProfileTextBytes);
      }
      continue;
    }
    if (std::strcmp(f.name, "count") == 0) {
      if (to_image) {
        img.setI32(i, s.profile.count);
      } else {
        s.profile.count = img.i32(i);
      }
      continue;
    }
    float* value = nullptr;
    if (std::strncmp(f.set_by, "PROFILE_SET.", 12) == 0) {
      float MissionProfile::* m = missionMember(f.set_by + 12);
      if (m != nullptr) value = &(s.profile.*m);
    } else if (setBy(i, "CASCADE_SET")) {
      const control::CascadeParamSpec* spec = control::findCascadeParam(f.name);
      if (spec != nullptr) value = &(c.*(spec->field));
    } else {
      value = settingsFloat(s, i);
    }
    if (value == nullptr) continue;  // a field this firmware does not bind: the ctest names it
    if (to_image) {
      img.setF32(i, *value);
    } else {
      *value = img.f32(i);
    }
  }
}

}  // namespace

size_t profileFieldOffset(size_t field) {
  size_t n = 0;
  for (size_t i = 0; i < field; ++i) n += profileFieldBytes(kFields[i].type);
  return n;
}

float ProfileImage::f32(size_t field) const {
  float v;
  std::memcpy(&v, bytes + profileFieldOffset(field), sizeof v);
  return v;
}

int32_t ProfileImage::i32(size_t field) const {
  int32_t v;
  std::memcpy(&v, bytes + profileFieldOffset(field), sizeof v);
  return v;
}

void ProfileImage::text(size_t field, char* out, size_t cap) const {
  if (cap == 0) return;
  const char* p = reinterpret_cast<const char*>(bytes + profileFieldOffset(field));
  size_t n = 0;
  while (n + 1 < cap && n + 1 < kProfileTextBytes && p[n] != '\0') {
    out[n] = p[n];
    ++n;
  }
  out[n] = '\0';
}

void ProfileImage::setF32(size_t field, float v) {
  std::memcpy(bytes + profileFieldOffset(field), &v, sizeof v);
}

void ProfileImage::setI32(size_t field, int32_t v) {
  std::memcpy(bytes + profileFieldOffset(field), &v, sizeof v);
}

void ProfileImage::setText(size_t field, const char* v) {
  char* p = reinterpret_cast<char*>(bytes + profileFieldOffset(field));
  std::memset(p, 0, kProfileTextBytes);
  for (size_t n = 0; n + 1 < kProfileTextBytes && v[n] != '\0'; ++n) p[n] = v[n];
}

double ProfileImage::number(size_t field) const {
  return kFields[field].type == FieldType::I32 ? static_cast<double>(i32(field))
                                               : static_cast<double>(f32(field));
}

bool ProfileImage::operator==(const ProfileImage& o) const {
  return std::memcmp(bytes, o.bytes, sizeof bytes) == 0;
}

int findProfileField(const char* name) {
  if (name == nullptr) return -1;
  for (size_t i = 0; i < kFieldCount; ++i) {
    if (std::strcmp(kFields[i].name, name) == 0) return static_cast<int>(i);
  }
  return -1;
}

bool configSettable(size_t field) {
  return field < kFieldCount && kFields[field].type != FieldType::Text &&
         std::strncmp(kFields[field].set_by, "PROFILE_SET", 11) != 0;
}

ProfileImage captureProfile(const Settings& s, const control::CascadeParams& c) {
  ProfileImage img;
  Settings s2 = s;
  control::CascadeParams c2 = c;
  transfer(img, s2, c2, true);
  return img;
}

void applyProfile(const ProfileImage& img, Settings& s, control::CascadeParams& c) {
  ProfileImage copy = img;
  transfer(copy, s, c, false);
}

ProfileImage defaultProfileImage() {
  return captureProfile(Settings{}, control::CascadeParams{});
}

bool checkProfileImage(const ProfileImage& img, char* why, size_t cap) {
  for (size_t i = 0; i < kFieldCount; ++i) {
    const profile::Field& f = kFields[i];
    if (f.type == FieldType::Text) {
      char t[kProfileTextBytes];
      img.text(i, t, sizeof t);
      const size_t n = std::strlen(t);
      bool ok = n >= f.min && n <= f.max;
      for (size_t k = 0; ok && k < n; ++k) ok = protocol::isTextParamChar(t[k]);
      if (!ok) {
        std::snprintf(why, cap, "%s: not 1-15 of A-Z a-z 0-9 _ -", f.name);
        return false;
      }
      if (f.choices[0] != '\0') {
        bool known = false;
        for (const char* c = f.choices; *c != '\0';) {
          const char* end = std::strchr(c, '|');
          const size_t len = end != nullptr ? static_cast<size_t>(end - c) : std::strlen(c);
          known = known || (len == n && std::strncmp(c, t, n) == 0);
          c += len + (end != nullptr ? 1 : 0);
        }
        if (!known) {
          std::snprintf(why, cap, "%s=%s unknown (valid: %s)", f.name, t, f.choices);
          return false;
        }
      }
      continue;
    }
    const double v = img.number(i);
    if (!(v >= f.min && v <= f.max)) {  // NaN fails too
      std::snprintf(why, cap, "%s=%g out of range: valid %g..%g", f.name, v, f.min, f.max);
      return false;
    }
  }
  Settings s;
  control::CascadeParams c;
  applyProfile(img, s, c);
  char reason[160];
  if (!control::validateCascadeParams(c, reason, sizeof reason) ||
      !checkProfile(s.profile, reason, sizeof reason, c.float_length_m)) {
    std::snprintf(why, cap, "%s", reason);
    return false;
  }
  return true;
}

size_t jsonValue(const ProfileImage& img, size_t field, char* out, size_t cap) {
  int n = 0;
  switch (kFields[field].type) {
    case FieldType::F32:
      n = std::snprintf(out, cap, "%.9g", static_cast<double>(img.f32(field)));
      break;
    case FieldType::I32:
      n = std::snprintf(out, cap, "%ld", static_cast<long>(img.i32(field)));
      break;
    case FieldType::Text: {
      char t[kProfileTextBytes];
      char escaped[2 * kProfileTextBytes];
      img.text(field, t, sizeof t);
      protocol::jsonEscape(t, escaped, sizeof escaped);
      n = std::snprintf(out, cap, "\"%s\"", escaped);
      break;
    }
  }
  return n < 0 ? 0 : static_cast<size_t>(n);
}

size_t canonicalLine(const ProfileImage& img, size_t field, char* out, size_t cap) {
  char value[40];
  if (kFields[field].type == FieldType::Text) {
    img.text(field, value, sizeof value);
  } else {
    jsonValue(img, field, value, sizeof value);
  }
  const int n = std::snprintf(out, cap, "%s=%s\n", kFields[field].name, value);
  return n < 0 ? 0 : static_cast<size_t>(n);
}

uint32_t crc32(const void* data, size_t len, uint32_t crc) {
  const auto* p = static_cast<const uint8_t*>(data);
  crc = ~crc;
  for (size_t i = 0; i < len; ++i) {
    crc ^= p[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

uint32_t profileHash(const ProfileImage& img) {
  uint32_t crc = 0;
  for (size_t i = 0; i < kFieldCount; ++i) {
    char line[64];
    const size_t n = canonicalLine(img, i, line, sizeof line);
    crc = crc32(line, n < sizeof line ? n : sizeof line - 1, crc);
  }
  return crc;
}

}  // namespace fs::espa
