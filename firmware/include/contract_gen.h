// generated — edit contract/float_contract.json, then `make contract` (tools/contract/gen.py)
// The contract's constants: reply strings, the STATUS grammar, MATE rules, phase labels, CSV
// columns, and the command numbers and behaviour enums. Standalone: config.h includes it.
#pragma once

#include <cstddef>
#include <cstdint>

// clang-format off
namespace fs {

inline constexpr uint8_t kProtocolVersion = 1;

// ESPA command numbers (ESP-NOW). 0 is ESPB's link probe: it carries no command.
enum class Cmd : uint8_t {
  Probe = 0,
  Go = 1,
  Listening = 2,
  Balance = 3,
  ClearSd = 4,
  SwitchAutoMode = 5,
  SendPackage = 6,
  TryUpload = 7,
  Params = 8,
  TestFreq = 9,
  TestSteps = 10,
  Debug = 11,
  HomeMotor = 12,
  Stop = 13,
  ParamsExt = 14,
  SyringeSet = 15,
  PidHold = 16,
  PidStep = 17,
  SurfaceOffset = 18,
  ProfileSet = 19,
  ProfileGet = 20,
  TimeSync = 21,
  CompanySet = 22,
  ControllerSet = 23,
  ListeningFrom = 24,
  CascadeSet = 25,
  CascadeGet = 26,
};

// How a command is answered: an ACK before it commits, or data that is the reply itself.
enum class CommandReply : uint8_t { Ack, Data, LivePacket };
// How it runs once committed: an instant handler, a job ticked until done, or the STOP path.
enum class CommandRun : uint8_t { Instant, Job, Stop };
// What ESPA checks before it acknowledges (contract 'preconditions').
enum class Precondition : uint8_t {
  None,  // nothing beyond the parameter ranges
  MotionAllowed,  // the syringe is homed and no emergency stop is latched
  Homed,  // the syringe is homed (a latched stop is cleared by the command itself)
  OtaPortal,  // the build has an OTA portal
  ControllerName,  // the name is a known depth controller
  CascadeParam,  // the name is a cascade parameter and the value passes that parameter's own check
  ValidProfile,  // the profile passes checkProfile (the shallow band lies above the deep band)
};
// The job a command runs as (None: instant or STOP).
enum class JobId : uint8_t {
  None,
  Mission,
  Replay,
  Balance,
  Ota,
  TestSteps,
  Homing,
  SyringeSet,
  PidHold,
  PidStep,
};

// Contract names of the enums above (float-sim --print-protocol).
inline constexpr const char* replyName(CommandReply v) {
  constexpr const char* kNames[] = {"ack", "data", "live_packet"};
  return kNames[static_cast<size_t>(v)];
}
inline constexpr const char* runName(CommandRun v) {
  constexpr const char* kNames[] = {"instant", "job", "stop"};
  return kNames[static_cast<size_t>(v)];
}
inline constexpr const char* preconditionName(Precondition v) {
  constexpr const char* kNames[] = {"none", "motion_allowed", "homed", "ota_portal", "controller_name", "cascade_param", "valid_profile"};
  return kNames[static_cast<size_t>(v)];
}
inline constexpr const char* jobIdName(JobId v) {
  constexpr const char* kNames[] = {"", "mission", "replay", "balance", "ota", "test_steps", "homing", "syringe_set", "pid_hold", "pid_step"};
  return kNames[static_cast<size_t>(v)];
}

// Reply strings (exact, from the seed).
inline constexpr const char* kFloatIdle = "FLOAT_IDLE";
inline constexpr const char* kFloatIdleWithData = "FLOAT_IDLE_W_DATA";
inline constexpr const char* kStopData = "STOP_DATA";
// The first data packet of a replay: "DATA_TOTAL <records> <bytes>".
inline constexpr const char* kDataTotal = "DATA_TOTAL";
inline constexpr const char* kErrPrefix = "ERR ";
inline constexpr const char* kLogPrefix = "# ";
// Pseudo-ACKs of the commands whose reply is data (never sent on air).
inline constexpr const char* kAckIsData = "DATA_OR_STOP_DATA";
inline constexpr const char* kAckIsLivePacket = "JSON_LIVE_PACKET";
inline constexpr const char* kStatusRequest = "STATUS";
inline constexpr size_t kMaxLineLen = 95;

struct NamedNumber {
  const char* name;
  double value;
};
struct NamedText {
  const char* name;
  const char* value;
};

// ESPB's STATUS line.
namespace status {
inline constexpr const char* kFormat = "<STATE> | <AM> | <CONN> | BATTERY: <mV> | RSSI: <dBm>";
inline constexpr const char* kHilSuffix = " | HIL";
inline constexpr const char* kAutoModeYes = "AUTO_MODE_YES";
inline constexpr const char* kAutoModeNo = "AUTO_MODE_NO";
inline constexpr const char* kConnOk = "CONN_OK";
inline constexpr const char* kConnLost = "CONN_LOST";
struct State {
  const char* name;
  int number;
  bool has_number;  // STATUS_ERROR has none
};
inline constexpr State kStates[] = {
    {"UNKNOWN", -1, true},
    {"CONNECTED", 0, true},
    {"CONNECTED_W_DATA", 1, true},
    {"EXECUTING_CMD", 2, true},
    {"STATUS_ERROR", 0, false},
};
}  // namespace status

// MATE ROV 2026 Task 4.1.
namespace mate {
inline constexpr int kProfiles = 2;
inline constexpr double kDeepTargetBottomM = 2.5;
inline constexpr double kShallowTargetTopM = 0.4;
inline constexpr double kToleranceM = 0.33;
inline constexpr double kHoldS = 30.0;
inline constexpr uint32_t kPacketPeriodMs = 5000;
inline constexpr int kHoldPackets = 7;
inline constexpr int kMinPackets = 20;
inline constexpr double kPeriodSlackS = 0.6;
inline constexpr const char* kCompanyNumber = "EX01";
// Every rule by its contract name (float-sim --print-protocol).
inline constexpr NamedNumber kNumbers[] = {
    {"profiles", 2.0},
    {"deep_target_bottom_m", 2.5},
    {"shallow_target_top_m", 0.4},
    {"tolerance_m", 0.33},
    {"hold_s", 30.0},
    {"packet_period_s", 5.0},
    {"hold_packets", 7.0},
    {"min_packets", 20.0},
    {"period_slack_s", 0.6},
};
inline constexpr NamedText kTexts[] = {
    {"company_number", "EX01"},
};
}  // namespace mate

// Phase labels of the mission's rows.
namespace phase {
inline constexpr const char* kIdle = "idle";
inline constexpr const char* kDescent = "descending";
inline constexpr const char* kDeepHold = "hold_deep";
inline constexpr const char* kAscent = "ascending";
inline constexpr const char* kShallowHold = "hold_shallow";
inline constexpr const char* kSurfaceWait = "surface_wait";
inline constexpr const char* kDone = "done";
inline constexpr const char* kAborted = "aborted";
inline constexpr NamedText kLabels[] = {
    {"idle", "idle"},
    {"descent", "descending"},
    {"deep_hold", "hold_deep"},
    {"ascent", "ascending"},
    {"shallow_hold", "hold_shallow"},
    {"surface_wait", "surface_wait"},
    {"done", "done"},
    {"aborted", "aborted"},
};
// Labels older firmware wrote, and what they are now.
inline constexpr NamedText kLegacy[] = {
    {"hold_2_5m", "hold_deep"},
    {"hold_40cm", "hold_shallow"},
};
}  // namespace phase

// CSV columns.
namespace csv {
// The spec's seven, first in every export.
inline constexpr const char* kSpecColumns[] = {"company_number", "profile_id", "time_s", "pressure_kpa", "depth_m", "phase", "sensor_depth_m"};
// The flash log's columns, in order (crc last).
inline constexpr const char* kFlashColumns[] = {
    "company_number",
    "profile_id",
    "time_s",
    "pressure_kpa",
    "depth_m",
    "phase",
    "sensor_depth_m",
    "seq",
    "syringe_u",
    "mission",
    "kind",
    "depth_top_m",
    "depth_bottom_m",
    "utc_ms",
    "hil",
    "crc",
};
// The flash log's header line.
inline constexpr const char* kFlashHeader = "company_number,profile_id,time_s,pressure_kpa,depth_m,phase,sensor_depth_m,seq,syringe_u,mission,kind,depth_top_m,depth_bottom_m,utc_ms,hil,crc\r\n";
}  // namespace csv

}  // namespace fs
// clang-format on
