#include "protocol/error_line.h"

#include <cstdio>
#include <cstring>

#include "protocol/command_line.h"
#include "protocol/safe_text.h"

namespace fs::protocol {
namespace {

bool knownSubject(const char* s, size_t n) {
  if (n == std::strlen(kErrNoSubject) && std::strncmp(s, kErrNoSubject, n) == 0) return true;
  if (n == std::strlen(kStatusCommand) && std::strncmp(s, kStatusCommand, n) == 0) return true;
  return findCommand(s, n) != nullptr;
}

bool fail(char* why, size_t cap, const char* text) {
  if (cap > 0) std::snprintf(why, cap, "%s", text);
  return false;
}

}  // namespace

size_t formatErrorText(ErrResult result, const char* subject, const char* detail, char* out, size_t cap) {
  if (cap == 0) return 0;
  const char* s = subject != nullptr && subject[0] != '\0' ? subject : kErrNoSubject;
  const int n =
      std::snprintf(out, cap, "%s %s %s", errResultName(result), s, detail != nullptr ? detail : "");
  replaceControlChars(out);
  if (n < 0) return 0;
  return static_cast<size_t>(n) < cap ? static_cast<size_t>(n) : cap - 1;
}

size_t formatErrorLine(ErrResult result, const char* subject, const char* detail, char* out, size_t cap) {
  const size_t prefix = std::strlen(kErrPrefix);
  if (cap <= prefix) {
    if (cap > 0) out[0] = '\0';
    return 0;
  }
  std::memcpy(out, kErrPrefix, prefix);
  return prefix + formatErrorText(result, subject, detail, out + prefix, cap - prefix);
}

bool checkErrorText(const char* text, char* why, size_t cap) {
  const char* sp = std::strchr(text, ' ');
  if (sp == nullptr) return fail(why, cap, "no subject after the result");
  bool known = false;
  for (size_t i = 0; i < kErrResultCount; ++i) {
    const char* name = errResultName(static_cast<ErrResult>(i));
    if (std::strlen(name) == static_cast<size_t>(sp - text) && std::strncmp(text, name, sp - text) == 0)
      known = true;
  }
  if (!known) return fail(why, cap, "unknown result");
  const char* subject = sp + 1;
  const char* end = std::strchr(subject, ' ');
  const size_t n = end != nullptr ? static_cast<size_t>(end - subject) : std::strlen(subject);
  if (!knownSubject(subject, n)) return fail(why, cap, "the subject is no command, STATUS or -");
  for (const char* c = text; *c != '\0'; ++c) {
    if (isControlChar(*c)) return fail(why, cap, "a control character");
  }
  return true;
}

}  // namespace fs::protocol
