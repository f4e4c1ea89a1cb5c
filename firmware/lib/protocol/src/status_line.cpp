#include "protocol/status_line.h"

#include <cstdio>

namespace fs::protocol {

const char* stateName(int state_number) {
  switch (state_number) {
    case -1:
      return "UNKNOWN";
    case 0:
      return "CONNECTED";
    case 1:
      return "CONNECTED_W_DATA";
    case 2:
      return "EXECUTING_CMD";
    default:
      return "STATUS_ERROR";
  }
}

size_t formatStatusLine(const BridgeStatus& status, char* buf, size_t cap) {
  const int n = std::snprintf(
      buf, cap, "%s | %s | %s | BATTERY: %u | RSSI: %d%s", stateName(status.state_number),
      status.auto_mode ? "AUTO_MODE_YES" : "AUTO_MODE_NO", status.conn_ok ? "CONN_OK" : "CONN_LOST",
      static_cast<unsigned>(status.battery_mv), status.rssi_dbm, status.hil ? " | HIL" : "");
  if (n < 0) return 0;
  return static_cast<size_t>(n) < cap ? static_cast<size_t>(n) : cap - 1;
}

}  // namespace fs::protocol
