// ESPB's STATUS line: `<STATE> | <AM> | <CONN> | BATTERY: <mV> | RSSI: <dBm>` (seed format), with
// ` | HIL` appended while the float reports HIL mode (kFlagSimulated): its depth is simulated.
#pragma once

#include <cstddef>
#include <cstdint>

namespace fs::protocol {

// ESPB's cached float state numbers (seed table). Anything else prints STATUS_ERROR.
enum class FloatState : int8_t { Unknown = -1, Connected = 0, ConnectedWithData = 1, Executing = 2 };

const char* stateName(int state_number);  // UNKNOWN, CONNECTED, CONNECTED_W_DATA, EXECUTING_CMD, STATUS_ERROR

struct BridgeStatus {
  int state_number = static_cast<int>(FloatState::Unknown);
  bool auto_mode = false;
  bool conn_ok = false;
  uint16_t battery_mv = 0;
  int rssi_dbm = 0;
  bool hil = false;  // the float's last frame carried kFlagSimulated
};

// Writes the line without a line ending; returns its length. The boot status formats as
// `UNKNOWN | AUTO_MODE_NO | CONN_LOST | BATTERY: 0 | RSSI: 0`.
size_t formatStatusLine(const BridgeStatus& status, char* buf, size_t cap);

}  // namespace fs::protocol
