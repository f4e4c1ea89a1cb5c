#include "protocol/signals.h"

#include <cmath>
#include <cstdio>
#include <cstring>

namespace fs::protocol {
namespace {

bool isValueChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
         c == '+' || c == '-';
}

bool isNameStart(char c) {
  return c >= 'a' && c <= 'z';
}
bool isNameChar(char c) {
  return isNameStart(c) || (c >= '0' && c <= '9') || c == '_';
}

bool fail(char* err, size_t cap, const char* why) {
  if (cap > 0) std::snprintf(err, cap, "%s", why);
  return false;
}

}  // namespace

SignalWriter::SignalWriter(char* out, size_t cap, const char* type) : out_(out), cap_(cap) {
  const int n = cap > 0 ? std::snprintf(out, cap, "SIG %s", type) : -1;
  if (n < 0 || static_cast<size_t>(n) >= cap) {
    ok_ = false;
    if (cap > 0) out[0] = '\0';
    return;
  }
  len_ = static_cast<size_t>(n);
}

void SignalWriter::append(const char* key, const char* value) {
  char clean[kSignalValueLen + 1];
  size_t n = 0;
  for (; value[n] != '\0' && n < kSignalValueLen; ++n) clean[n] = isValueChar(value[n]) ? value[n] : '_';
  clean[n] = '\0';
  if (n == 0 || value[n] != '\0' || cap_ == 0) {  // empty or too long: not a value
    ok_ = false;
    return;
  }
  const size_t need = 1 + std::strlen(key) + 1 + n;
  if (len_ + need >= cap_) {
    ok_ = false;
    return;
  }
  std::snprintf(out_ + len_, cap_ - len_, " %s=%s", key, clean);
  len_ += need;
}

SignalWriter& SignalWriter::token(const char* key, const char* value) {
  append(key, value != nullptr ? value : "");
  return *this;
}

SignalWriter& SignalWriter::number(const char* key, double value, int decimals) {
  if (!std::isfinite(value)) return *this;  // missing, never "nan"
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  append(key, text);
  return *this;
}

SignalWriter& SignalWriter::integer(const char* key, long long value) {
  char text[24];
  std::snprintf(text, sizeof text, "%lld", value);
  append(key, text);
  return *this;
}

bool checkSignal(const char* text, char* err, size_t cap) {
  if (text == nullptr || std::strncmp(text, kSignalPrefix, 4) != 0)
    return fail(err, cap, "does not start with SIG");
  if (std::strlen(text) >= kSignalLen) return fail(err, cap, "longer than a signal line");
  const char* p = text + 4;
  if (!isNameStart(*p)) return fail(err, cap, "the type must start with a-z");
  while (isNameChar(*p)) ++p;
  char keys[16][kSignalValueLen + 1];
  size_t count = 0;
  while (*p != '\0') {
    if (*p != ' ') return fail(err, cap, "fields are separated by one space");
    ++p;
    const char* key = p;
    if (!isNameStart(*p)) return fail(err, cap, "a key must start with a-z");
    while (isNameChar(*p)) ++p;
    const size_t key_len = static_cast<size_t>(p - key);
    if (*p != '=') return fail(err, cap, "a field is key=value");
    if (key_len > kSignalValueLen || count == 16) return fail(err, cap, "too many or too long keys");
    for (size_t i = 0; i < count; ++i) {
      if (std::strlen(keys[i]) == key_len && std::memcmp(keys[i], key, key_len) == 0)
        return fail(err, cap, "a key appears twice");
    }
    std::memcpy(keys[count], key, key_len);
    keys[count++][key_len] = '\0';
    const char* value = ++p;
    while (isValueChar(*p)) ++p;
    const size_t value_len = static_cast<size_t>(p - value);
    if (value_len == 0 || value_len > kSignalValueLen) return fail(err, cap, "a value is 1..32 characters");
    if (*p != '\0' && *p != ' ') return fail(err, cap, "a value holds only A-Z a-z 0-9 _ . + -");
  }
  return true;
}

const char* busyStateName(BusyState s) {
  return sig::name(s);
}

const char* notCommittedWhyName(NotCommittedWhy w) {
  return sig::name(w);
}

const char* safeActionName(SafeAction a) {
  return sig::name(a);
}

void formatBusy(char* out, size_t cap, const char* cmd, BusyState state, const char* job) {
  SignalWriter w(out, cap, sig::kBusy);
  w.token("cmd", cmd).token("state", busyStateName(state));
  if (job != nullptr && job[0] != '\0') w.token("job", job);
}

void formatNotCommitted(char* out, size_t cap, const char* cmd, uint16_t seq, NotCommittedWhy why) {
  SignalWriter(out, cap, sig::kNotCommitted)
      .token("cmd", cmd)
      .integer("seq", seq)
      .token("why", notCommittedWhyName(why));
}

void formatSafeAction(char* out, size_t cap, SafeAction action, const char* cause, float u, bool moved) {
  SignalWriter w(out, cap, sig::kSafeAction);
  w.token("action", safeActionName(action))
      .token("cause", cause != nullptr && cause[0] != '\0' ? cause : "none");
  if (u >= 0.0f) w.number("u", u, 3);
  w.integer("moved", moved ? 1 : 0);
}

void formatBenchBegin(char* out, size_t cap, const BenchBegin& b) {
  SignalWriter w(out, cap, sig::kBenchBegin);
  w.token("test", b.test).number("dur_s", b.dur_s, 1);
  if (b.u >= 0.0f) w.number("u", b.u, 4);
  if (b.target_m >= 0.0f) w.number("target_m", b.target_m, 3);
  if (b.controller != nullptr) w.token("controller", b.controller);
}

void formatBenchSample(char* out, size_t cap, const BenchSample& s) {
  SignalWriter w(out, cap, sig::kBenchSample);
  w.integer("t_ms", s.t_ms).number("depth_m", s.depth_m, 3);
  if (s.u >= 0.0f) w.number("u", s.u, 4);
  w.integer("motor_pos", s.motor_pos);
}

void formatBenchEnd(char* out, size_t cap, const char* test, BenchResult result) {
  SignalWriter w(out, cap, sig::kBenchEnd);
  w.token("test", test).token("result", result == BenchResult::Done ? "done" : "aborted");
  if (result == BenchResult::AbortedByStop) w.token("cause", "stop");
  if (result == BenchResult::AbortedByTofGuard) w.token("cause", "tof_guard");
}

void formatJobBegin(char* out, size_t cap, const char* job, JobCause cause, float elapsed_s, float expect_s) {
  SignalWriter w(out, cap, sig::kJob);
  w.token("job", job).token("phase", elapsed_s >= 0.0f ? "running" : "begin");
  w.token("cause", sig::name(cause));
  if (elapsed_s >= 0.0f) w.number("elapsed_s", elapsed_s, 1);
  if (expect_s >= 0.0f) w.number("expect_s", expect_s, 1);
}

const char* powerModeName(PowerMode m) {
  return sig::name(m);
}

void formatPowerBegin(char* out, size_t cap, float wait_s, float stroke_u, uint32_t speed_hz, float u) {
  SignalWriter(out, cap, sig::kPowerBegin)
      .number("wait_s", wait_s, 1)
      .number("stroke_u", stroke_u, 3)
      .integer("speed_hz", speed_hz)
      .number("u", u, 4);
}

void formatPowerMode(char* out, size_t cap, const PowerFigures& f) {
  SignalWriter(out, cap, sig::kPower)
      .token("mode", powerModeName(f.mode))
      .number("mean_ma", f.mean_ma, 1)
      .number("peak_ma", f.peak_ma, 1)
      .integer("mean_mv", f.mean_mv)
      .integer("min_mv", f.min_mv)
      .integer("n", f.n)
      .number("dur_s", f.dur_s, 2);
}

void formatPowerEnd(char* out, size_t cap, PowerEnd end) {
  static constexpr const char* kCauses[] = {"", "stop", "tof_guard", "timeout", "no_reading"};
  SignalWriter w(out, cap, sig::kPowerEnd);
  w.token("result", end == PowerEnd::Done ? "done" : "aborted");
  if (end != PowerEnd::Done) w.token("cause", kCauses[static_cast<int>(end)]);
}

void formatJobEnd(char* out, size_t cap, const char* job, JobResult result) {
  SignalWriter(out, cap, sig::kJob)
      .token("job", job)
      .token("phase", "end")
      .token("result", sig::name(result));
}

}  // namespace fs::protocol
