#include "protocol/status_line.h"

#include <cstdio>

#include "float_common.h"

namespace fs::protocol {

// The contract's STATUS states by number; a number it does not list is the one without (STATUS_ERROR).
const char* stateName(int state_number) {
  const char* error = "STATUS_ERROR";
  for (const fs::status::State& s : fs::status::kStates) {
    if (!s.has_number) {
      error = s.name;
    } else if (s.number == state_number) {
      return s.name;
    }
  }
  return error;
}

size_t formatStatusLine(const BridgeStatus& status, char* buf, size_t cap) {
  char cfg[24] = "";
  if (status.has_cfg)
    std::snprintf(cfg, sizeof cfg, "%s%08lx", fs::status::kCfgSuffix, static_cast<unsigned long>(status.cfg));
  char current[32] = "";
  if (status.has_current)
    std::snprintf(current, sizeof current, "%s%ld", fs::status::kCurrentSuffix,
                  static_cast<long>(status.current_ma));
  char contract[32];
  if (status.has_float_contract)
    std::snprintf(contract, sizeof contract, "%s%s/%08lx", fs::status::kContractSuffix, fs::kContractHash,
                  static_cast<unsigned long>(status.float_contract));
  else
    std::snprintf(contract, sizeof contract, "%s%s", fs::status::kContractSuffix, fs::kContractHash);
  const int n = std::snprintf(
      buf, cap, "%s | %s | %s | BATTERY: %u | RSSI: %d%s%s%s%s", stateName(status.state_number),
      status.auto_mode ? fs::status::kAutoModeYes : fs::status::kAutoModeNo,
      status.conn_ok ? fs::status::kConnOk : fs::status::kConnLost, static_cast<unsigned>(status.battery_mv),
      status.rssi_dbm, status.hil ? fs::status::kHilSuffix : "", cfg, current, contract);
  if (n < 0) return 0;
  return static_cast<size_t>(n) < cap ? static_cast<size_t>(n) : cap - 1;
}

}  // namespace fs::protocol
