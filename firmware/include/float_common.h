// Shared protocol of ESPA (float), ESPB (bridge) and the station: command numbers, the command
// table, reply strings and the fixed-size ESP-NOW frames. Portable C++17, no Arduino.h.
//
// Rules:
// - Command numbers are append-only: 1..18 are the seed's contract, extensions start at 19.
// - The station's Python table (server/float_station/protocol.py) mirrors kCommands; a test compares
//   the two through `float-sim --print-protocol`.
// - Frames carry a protocol version byte and are accepted only with their exact size.
#pragma once

#include <cstddef>
#include <cstdint>

namespace fs {

inline constexpr uint8_t kProtocolVersion = 1;

// ESPA command numbers (ESP-NOW). 0 is ESPB's link probe: it carries no command and never touches
// ESPA's command state.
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
  // Extensions (append-only).
  ProfileSet = 19,
  ProfileGet = 20,
  TimeSync = 21,
  CompanySet = 22,
  ControllerSet = 23,
  ListeningFrom = 24,
  CascadeSet = 25,
  CascadeGet = 26,
};

// Reply strings (exact, from the seed).
inline constexpr const char* kFloatIdle = "FLOAT_IDLE";
inline constexpr const char* kFloatIdleWithData = "FLOAT_IDLE_W_DATA";
inline constexpr const char* kStopData = "STOP_DATA";
// The first data packet of LISTENING and LISTENING_FROM: "DATA_TOTAL <records> <bytes>", the number of
// record packets the replay will send and their bytes as ESPB prints them (each line with its "\r\n").
// Not JSON on purpose: a station that predates it reads an unknown line, journals and shows it, and
// never mistakes it for a record; a station talking to an older float simply gets no total.
inline constexpr const char* kDataTotal = "DATA_TOTAL";
// Prefix of ESPB's explicit error lines on USB (the reference dropped bad lines silently).
inline constexpr const char* kErrPrefix = "ERR ";

// How a parameter travels: as f32 in payload.f[slot], as i32 in payload.i[slot], as u16 in
// payload.u16[slot], as u64 in payload.u64[slot] (TIME_SYNC), or as a short token in payload.text
// (COMPANY_SET; min/max are then its length bounds, characters A-Z a-z 0-9 _ -).
enum class ParamKind : uint8_t { F32, I32, U16, U64, Text };

struct ParamSpec {
  const char* name;
  ParamKind kind;
  uint8_t slot;  // index into the payload array of that kind
  double min;    // valid range, checked by ESPA (ESPB checks syntax and the type's own range)
  double max;
  const char* unit;
  const char* choices = "";  // Text only: the values ESPA accepts, '|'-separated ("" = any valid token)
};

inline constexpr int kMaxParams = 8;

struct CommandSpec {
  const char* name;  // the GUI / USB string
  Cmd number;
  const char* ack;  // acceptance reply; for LISTENING(_FROM) and SEND_PACKAGE the data is the reply
  uint8_t param_count;
  ParamSpec params[kMaxParams];
  const char* effect;   // one line, for README and /docs
  const char* group;    // where the dashboard's panel lists it: Mission, Tuning, Bench or Maintenance
  const char* confirm;  // what a person must agree to before it is sent ("" = no confirmation)
};

// Pseudo-ACKs of the two commands whose reply is data (never sent on air).
inline constexpr const char* kAckIsData = "DATA_OR_STOP_DATA";
inline constexpr const char* kAckIsLivePacket = "JSON_LIVE_PACKET";

// The command table: GUI string <-> number <-> parameters <-> ACK. Ranges: TEST_FREQ is clamped by
// ESPA to 10..1200 (seed) so the accepted syntax is the u16 range; the others are rejected when out
// of range.
inline constexpr CommandSpec kCommands[] = {
    {"GO",
     Cmd::Go,
     "GO_RECVD",
     0,
     {},
     "Run the two MATE vertical profiles (pre-descent packet first)",
     "Mission",
     "Start the mission now: the float dives and flies both profiles on its own"},
    {"LISTENING",
     Cmd::Listening,
     kAckIsData,
     0,
     {},
     "Replay the flash log as JSON data packets, then STOP_DATA",
     "Mission",
     ""},
    {"BALANCE",
     Cmd::Balance,
     "CMD3_RECVD",
     0,
     {},
     "Purge air: cycle the syringe until the float sinks (needs homing)",
     "Bench",
     "Cycle the syringe until the float sinks: it must be homed and in the water"},
    {"CLEAR_SD",
     Cmd::ClearSd,
     "CMD4_RECVD",
     0,
     {},
     "Clear the flash CSV log and the legacy buffer",
     "Maintenance",
     "Erase the float's flash mission log: records not yet downloaded are lost"},
    {"SWITCH_AUTO_MODE", Cmd::SwitchAutoMode, "SWITCH_AM_RECVD", 0, {}, "Toggle Auto Mode", "Mission", ""},
    {"SEND_PACKAGE", Cmd::SendPackage, kAckIsLivePacket, 0, {}, "Send one live JSON snapshot", "Mission", ""},
    {"TRY_UPLOAD",
     Cmd::TryUpload,
     "TRY_UPLOAD_RECVD",
     0,
     {},
     "Open the 5-minute OTA access point, then restore ESP-NOW",
     "Maintenance",
     "Open the OTA access point for 5 minutes: ESP-NOW is off meanwhile, so no command (not even STOP) "
     "reaches the float"},
    {"PARAMS",
     Cmd::Params,
     "CHNG_PARMS_RECVD",
     3,
     {{"kp", ParamKind::F32, 0, 0.0, 100.0, "1/m"},
      {"ki", ParamKind::F32, 1, 0.0, 100.0, "1/(m*s)"},
      {"kd", ParamKind::F32, 2, 0.0, 100.0, "s/m"}},
     "Set the PID gains (travel fraction per metre)",
     "Tuning",
     ""},
    {"TEST_FREQ",
     Cmd::TestFreq,
     "TEST_FREQ_RECVD",
     1,
     {{"freq", ParamKind::U16, 0, 0.0, 65535.0, "steps/s"}},
     "Set the test-move speed, clamped to 10..1200 steps/s",
     "Bench",
     ""},
    {"TEST_STEPS",
     Cmd::TestSteps,
     "TEST_STEPS_RECVD",
     1,
     {{"n", ParamKind::I32, 0, -2147483648.0, 2147483647.0, "steps"}},
     "Move the motor by n relative steps at the test speed",
     "Bench",
     ""},
    {"DEBUG", Cmd::Debug, "DEBUG_MODE_RECVD", 0, {}, "Toggle debug forwarding", "Maintenance", ""},
    {"HOME_MOTOR", Cmd::HomeMotor, "HOME_RECVD", 0, {}, "Run TOF homing", "Bench", ""},
    {"STOP",
     Cmd::Stop,
     "STOP_RECVD",
     0,
     {},
     "Emergency stop: motor stopped, outputs off, back to idle",
     "Mission",
     ""},
    {"PARAMS_EXT",
     Cmd::ParamsExt,
     "CHNG_PID_EXT_RECVD",
     2,
     {{"period_ms", ParamKind::F32, 0, 20.0, 500.0, "ms"}, {"alpha_d", ParamKind::F32, 1, 0.05, 1.0, ""}},
     "Set the PID tick period and derivative filter coefficient",
     "Tuning",
     ""},
    {"SYRINGE_SET",
     Cmd::SyringeSet,
     "SYRINGE_SET_RECVD",
     2,
     {{"u", ParamKind::F32, 0, 0.0, 1.0, ""}, {"dur_s", ParamKind::F32, 1, 0.5, 300.0, "s"}},
     "Bench: drive the syringe to u for dur_s seconds, logging depth (no PID)",
     "Bench",
     ""},
    {"PID_HOLD",
     Cmd::PidHold,
     "PID_HOLD_RECVD",
     2,
     {{"depth_m", ParamKind::F32, 0, 0.1, 5.0, "m"}, {"dur_s", ParamKind::F32, 1, 1.0, 600.0, "s"}},
     "Bench: hold depth_m (bottom reference) for dur_s seconds with the PID, logging at 5 Hz",
     "Bench",
     ""},
    {"PID_STEP",
     Cmd::PidStep,
     "PID_STEP_RECVD",
     1,
     {{"depth_m", ParamKind::F32, 0, 0.1, 5.0, "m"}},
     "Bench: PID step response to depth_m for up to 60 s, logging at 10 Hz",
     "Bench",
     ""},
    {"SURFACE_OFFSET",
     Cmd::SurfaceOffset,
     "SURFACE_OFF_RECVD",
     1,
     {{"m", ParamKind::F32, 0, 0.0, 1.0, "m"}},
     "Set how far below the waterline the top of the float rests when floating",
     "Tuning",
     ""},
    // ---- Extensions (append-only, numbers 19+) ----
    {"PROFILE_SET",
     Cmd::ProfileSet,
     "PROFILE_SET_RECVD",
     7,
     {{"count", ParamKind::I32, 0, 1.0, 10.0, ""},
      {"deep_bottom_m", ParamKind::F32, 1, 0.3, 5.0, "m"},
      {"shallow_top_m", ParamKind::F32, 2, 0.0, 3.0, "m"},
      {"tolerance_m", ParamKind::F32, 3, 0.005, 1.0, "m"},
      {"hold_s", ParamKind::F32, 4, 1.0, 600.0, "s"},
      {"descent_timeout_s", ParamKind::F32, 5, 5.0, 900.0, "s"},
      {"ascent_timeout_s", ParamKind::F32, 6, 5.0, 900.0, "s"}},
     "Set the mission profile (persisted); the shallow band must lie above the deep band",
     "Mission",
     ""},
    {"PROFILE_GET",
     Cmd::ProfileGet,
     "PROFILE_GET_RECVD",
     0,
     {},
     "Send the mission profile, company number and surface offset as one JSON packet",
     "Mission",
     ""},
    {"TIME_SYNC",
     Cmd::TimeSync,
     "TIME_SYNC_RECVD",
     1,
     {{"unix_ms", ParamKind::U64, 0, 1577836800000.0, 4102444800000.0, "ms"}},
     "Set the float's UTC clock (packets then carry UTC)",
     "Mission",
     ""},
    {"COMPANY_SET",
     Cmd::CompanySet,
     "COMPANY_SET_RECVD",
     1,
     {{"company", ParamKind::Text, 0, 1.0, 15.0, ""}},
     "Set the MATE company number carried in every packet (persisted)",
     "Mission",
     ""},
    {"CONTROLLER_SET",
     Cmd::ControllerSet,
     "CONTROLLER_SET_RECVD",
     1,
     {{"name", ParamKind::Text, 0, 1.0, 15.0, "", "cascade|pid"}},
     "Choose the depth controller for GO and the bench commands: cascade (default) or pid (the seed's) "
     "(persisted)",
     "Tuning",
     ""},
    {"LISTENING_FROM",
     Cmd::ListeningFrom,
     kAckIsData,
     1,
     {{"from_seq", ParamKind::I32, 0, 1.0, 2147483647.0, ""}},
     "Resume a download: replay the flash log's records with seq >= from_seq, then STOP_DATA",
     "Mission",
     ""},
    {"CASCADE_SET",
     Cmd::CascadeSet,
     "CASCADE_SET_RECVD",
     2,
     {{"name", ParamKind::Text, 0, 1.0, 15.0, ""}, {"value", ParamKind::F32, 4, -1.0e6, 1.0e6, ""}},
     "Set one cascade-controller parameter by name; the float checks it against that parameter's own "
     "range (RAM until reboot; CASCADE_GET lists names and ranges)",
     "Tuning",
     ""},
    {"CASCADE_GET",
     Cmd::CascadeGet,
     "CASCADE_GET_RECVD",
     0,
     {},
     "Send every cascade-controller parameter with its value and valid range as JSON packets",
     "Tuning",
     ""},
};

inline constexpr size_t kCommandCount = sizeof(kCommands) / sizeof(kCommands[0]);

// Looks up a command by its GUI string (exact, case-sensitive) or number; nullptr when unknown.
const CommandSpec* findCommand(const char* name, size_t len);
const CommandSpec* findCommand(Cmd number);

// ---- ESP-NOW frames ------------------------------------------------------------------------------

// ESPB -> ESPA. `seq` numbers each command sent by ESPB (0 for the probe) so that ESPA can answer a
// retried frame without executing the command twice.
struct __attribute__((packed)) CommandFrame {
  uint8_t version;  // kProtocolVersion
  uint8_t command;  // Cmd
  uint16_t seq;
  union {
    float f[8];
    int32_t i[8];
    uint16_t u16[16];
    uint64_t u64[4];
    char text[32];
  } payload;
};
static_assert(sizeof(CommandFrame) == 36, "CommandFrame is 36 bytes on the air");

// What an ESPA frame carries.
enum class ReplyKind : uint8_t {
  Heartbeat = 1,  // text = FLOAT_IDLE or FLOAT_IDLE_W_DATA; seq = the last command decided (see below)
  Ack = 2,        // text = acceptance ACK; seq = the command's seq
  Data = 3,       // text = one JSON packet (record, live, pre-descent) or STOP_DATA
  Log = 4,        // text = a human log line (debug forwarding, bench logs, events)
  Error = 5,      // text = why a command was rejected, e.g. "SYRINGE_SET u=1.5 out of range [0, 1]"
  Signal = 6,     // text = one machine signal, "SIG <type> key=value ..." (protocol/signals.h)
};

// Bits of ReplyFrame::flags: ESPA's own view, so ESPB never guesses.
inline constexpr uint8_t kFlagAutoMode = 0x01;
inline constexpr uint8_t kFlagHasData = 0x02;
inline constexpr uint8_t kFlagExecuting = 0x04;
// Heartbeats only: the command of the heartbeat's seq was acknowledged but NOT committed (its ACK's
// delivery was not confirmed to ESPA, though ESPB may have printed it). ESPB turns this into
// "# NAME not committed", so the station never takes an ACK it saw for a command that ran. Repeated
// in every heartbeat until the next command, so one lost frame does not lose the notice.
inline constexpr uint8_t kFlagNotCommitted = 0x08;
// Every frame while ESPA runs in HIL mode (console SIM_ON): its depth comes from the simulated pool,
// not from the Bar02. ESPB appends `| HIL` to its STATUS line so the station marks it. Older ESPBs
// ignore the bit.
inline constexpr uint8_t kFlagSimulated = 0x10;

inline constexpr size_t kReplyTextLen = 240;

// ESPA -> ESPB.
struct __attribute__((packed)) ReplyFrame {
  uint8_t version;  // kProtocolVersion
  uint8_t kind;     // ReplyKind
  uint16_t seq;     // Ack: the command's seq; Data: record sequence number; otherwise 0
  uint16_t battery_mv;
  uint8_t flags;
  uint8_t send_id;           // ESPA's send number (low byte): a resend after a lost delivery report keeps it
  char text[kReplyTextLen];  // NUL-terminated
};
static_assert(sizeof(ReplyFrame) == 248, "ReplyFrame is 248 bytes on the air (ESP-NOW max 250)");

// Exact-size, version-checked decoding of received bytes. Return false (and leave `out` untouched)
// for anything else.
bool decodeCommandFrame(const uint8_t* data, size_t len, CommandFrame& out);
bool decodeReplyFrame(const uint8_t* data, size_t len, ReplyFrame& out);

// ---- LEDs ----------------------------------------------------------------------------------------

// ESPB's built-in LED (GPIO2). ESPA's RGB states are LEDState in lib/float_app (seed: deliberately
// independent enums).
enum FloatLEDState : uint8_t { LED_IDLE = 0, LED_ERROR = 1, LED_OFF = 2 };

}  // namespace fs
