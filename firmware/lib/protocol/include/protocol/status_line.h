// ESPB's STATUS line: `<STATE> | <AM> | <CONN> | BATTERY: <mV> | RSSI: <dBm>` (seed format), with
// ` | HIL` appended while the float reports HIL mode (kFlagSimulated): its depth is simulated, then
// ` | CFG <8 hex>` once a heartbeat carried the float profile's hash, then ` | CURRENT: <mA>` once a
// heartbeat carried the float's current draw (INA219; docs/power.md), then always ` | CONTRACT <8 hex>`
// (the contract this ESPB was built from) with `/<8 hex>` (the float's) once a heartbeat carried it.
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
  bool hil = false;      // the float's last frame carried kFlagSimulated
  bool has_cfg = false;  // a heartbeat carried the float profile's hash
  uint32_t cfg = 0;
  bool has_current = false;  // a heartbeat carried the float's current draw
  int32_t current_ma = 0;
  bool has_float_contract = false;  // a heartbeat carried the contract hash ESPA was built from
  uint32_t float_contract = 0;
};

// Room for the longest line: every suffix, the widest numbers and the terminating NUL.
inline constexpr size_t kStatusLineMax = 160;

// Writes the line without a line ending; returns its length. The boot status formats as
// `UNKNOWN | AUTO_MODE_NO | CONN_LOST | BATTERY: 0 | RSSI: 0 | CONTRACT <kContractHash>`.
size_t formatStatusLine(const BridgeStatus& status, char* buf, size_t cap);

}  // namespace fs::protocol
