// ESPA's machine signals (protocol/signals.h): each formatted by the protocol library and sent
// through Context::signal, beside the human event line the caller prints.
#include "context.h"

namespace fs::espa {

void Context::signalBusy(const char* cmd, protocol::BusyState state, const char* job) {
  char text[protocol::kSignalLen];
  protocol::formatBusy(text, sizeof text, cmd, state, job);
  signal(text);
}

void Context::signalNotCommitted(const char* cmd, uint16_t seq, protocol::NotCommittedWhy why, bool radio) {
  char text[protocol::kSignalLen];
  protocol::formatNotCommitted(text, sizeof text, cmd, seq, why);
  if (radio) {
    signal(text);
  } else {
    consoleLine(text);
  }
}

void Context::signalSafeAction(protocol::SafeAction action, const char* cause, float u, bool moved) {
  char text[protocol::kSignalLen];
  protocol::formatSafeAction(text, sizeof text, action, cause, u, moved);
  signal(text);
}

void Context::signalBenchBegin(const protocol::BenchBegin& b) {
  char text[protocol::kSignalLen];
  protocol::formatBenchBegin(text, sizeof text, b);
  signal(text);
}

void Context::signalBenchSample(const protocol::BenchSample& s) {
  char text[protocol::kSignalLen];
  protocol::formatBenchSample(text, sizeof text, s);
  signal(text);
}

void Context::signalBenchEnd(const char* test, protocol::BenchResult result) {
  char text[protocol::kSignalLen];
  protocol::formatBenchEnd(text, sizeof text, test, result);
  signal(text);
}

}  // namespace fs::espa
