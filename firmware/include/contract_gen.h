// generated — edit contract/float_contract.json, then `make contract` (tools/contract/gen.py)
// The contract's constants: reply strings, the STATUS grammar, MATE rules, phase labels, CSV
// columns, and the command numbers and behaviour enums. Standalone: config.h includes it.
#pragma once

#include <cstddef>
#include <cstdint>

// clang-format off
namespace fs {

inline constexpr uint8_t kProtocolVersion = 1;
// The contract's fingerprint (8 hex digits): ESPA sends it in its heartbeat, ESPB in STATUS.
inline constexpr const char* kContractHash = "2326af0e";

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
  ConfigGet = 27,
  ConfigSet = 28,
  ConfigReset = 29,
  CascadeTry = 30,
  PowerTest = 31,
  LogFetch = 32,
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
  ProfileField,  // the name is a numeric float-profile field that CONFIG_SET may write (not one of PROFILE_SET's) and the value passes its own range and the profile's checks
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
  PowerTest,
  LogFetch,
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
  constexpr const char* kNames[] = {"none", "motion_allowed", "homed", "ota_portal", "controller_name", "cascade_param", "valid_profile", "profile_field"};
  return kNames[static_cast<size_t>(v)];
}
inline constexpr const char* jobIdName(JobId v) {
  constexpr const char* kNames[] = {"", "mission", "replay", "balance", "ota", "test_steps", "homing", "syringe_set", "pid_hold", "pid_step", "power_test", "log_fetch"};
  return kNames[static_cast<size_t>(v)];
}

// Reply strings (exact, from the seed).
inline constexpr const char* kFloatIdle = "FLOAT_IDLE";
inline constexpr const char* kFloatIdleWithData = "FLOAT_IDLE_W_DATA";
inline constexpr const char* kStopData = "STOP_DATA";
// The first data packet of a replay: "DATA_TOTAL <records> <bytes>".
inline constexpr const char* kDataTotal = "DATA_TOTAL";
inline constexpr const char* kErrPrefix = "ERR ";
// Every error line is "ERR <result> <subject> <detail>" (protocol/error_line.h).
enum class ErrResult : uint8_t {
  BadLine,
  BridgeBusy,
  NotDelivered,
  Refused,
};
inline constexpr const char* errResultName(ErrResult v) {
  constexpr const char* kNames[] = {"bad_line", "bridge_busy", "not_delivered", "refused"};
  return static_cast<size_t>(v) < sizeof kNames / sizeof *kNames ? kNames[static_cast<size_t>(v)] : "?";
}
inline constexpr size_t kErrResultCount = 4;
// The subject of an error line about no command.
inline constexpr const char* kErrNoSubject = "-";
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
// Then the float profile's hash from ESPA's heartbeat, 8 lowercase hex digits.
inline constexpr const char* kCfgSuffix = " | CFG ";
// Then the float's current draw in whole mA from ESPA's heartbeat (docs/power.md).
inline constexpr const char* kCurrentSuffix = " | CURRENT: ";
// Last, always: ESPB's contract hash, then '/' and the float's once a heartbeat carried it.
inline constexpr const char* kContractSuffix = " | CONTRACT ";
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

// Machine signals: SIG <type> key=value ... (protocol/signals.h).
namespace sig {
inline constexpr const char* kPrefix = "SIG ";
inline constexpr size_t kMaxLen = 199;  // characters, without the NUL
inline constexpr size_t kValueLen = 32;
inline constexpr const char* kBusy = "busy";
inline constexpr const char* kNotCommitted = "not_committed";
inline constexpr const char* kSafeAction = "safe_action";
inline constexpr const char* kBenchBegin = "bench_begin";
inline constexpr const char* kBenchSample = "bench_sample";
inline constexpr const char* kBenchEnd = "bench_end";
inline constexpr const char* kPowerBegin = "power_begin";
inline constexpr const char* kPower = "power";
inline constexpr const char* kPowerEnd = "power_end";
inline constexpr const char* kJob = "job";
inline constexpr const char* kTypes[] = {kBusy, kNotCommitted, kSafeAction, kBenchBegin, kBenchSample, kBenchEnd, kPowerBegin, kPower, kPowerEnd, kJob};
enum class BusyState : uint8_t { Booting, AwaitingAck, Executing };
inline constexpr const char* name(BusyState v) {
  constexpr const char* kNames[] = {"booting", "awaiting_ack", "executing"};
  return static_cast<size_t>(v) < sizeof kNames / sizeof *kNames ? kNames[static_cast<size_t>(v)] : "?";
}
enum class NotCommittedWhy : uint8_t { AckUndelivered, NoDeliveryReport, Superseded };
inline constexpr const char* name(NotCommittedWhy v) {
  constexpr const char* kNames[] = {"ack_undelivered", "no_delivery_report", "superseded"};
  return static_cast<size_t>(v) < sizeof kNames / sizeof *kNames ? kNames[static_cast<size_t>(v)] : "?";
}
enum class SafeAction : uint8_t { SlowSink, Park, Surface, MotionBlocked };
inline constexpr const char* name(SafeAction v) {
  constexpr const char* kNames[] = {"slow_sink", "park", "surface", "motion_blocked"};
  return static_cast<size_t>(v) < sizeof kNames / sizeof *kNames ? kNames[static_cast<size_t>(v)] : "?";
}
enum class PowerMode : uint8_t { Waiting, Filling, Emptying };
inline constexpr const char* name(PowerMode v) {
  constexpr const char* kNames[] = {"waiting", "filling", "emptying"};
  return static_cast<size_t>(v) < sizeof kNames / sizeof *kNames ? kNames[static_cast<size_t>(v)] : "?";
}
enum class JobCause : uint8_t { Boot, Command };
inline constexpr const char* name(JobCause v) {
  constexpr const char* kNames[] = {"boot", "command"};
  return static_cast<size_t>(v) < sizeof kNames / sizeof *kNames ? kNames[static_cast<size_t>(v)] : "?";
}
enum class JobResult : uint8_t { Done, Failed, Aborted };
inline constexpr const char* name(JobResult v) {
  constexpr const char* kNames[] = {"done", "failed", "aborted"};
  return static_cast<size_t>(v) < sizeof kNames / sizeof *kNames ? kNames[static_cast<size_t>(v)] : "?";
}
}  // namespace sig

// The flash log's record kinds (its kind column; mission_log/record.h).
namespace record {
enum class Kind : uint8_t { PreDescent, Judge, Sample, Event };
inline constexpr const char* name(Kind v) {
  constexpr const char* kNames[] = {"pre_descent", "judge", "sample", "event"};
  return static_cast<size_t>(v) < sizeof kNames / sizeof *kNames ? kNames[static_cast<size_t>(v)] : "?";
}
inline constexpr Kind kAll[] = {Kind::PreDescent, Kind::Judge, Kind::Sample, Kind::Event};
// LISTENING replays these; LOG_FETCH every kind.
inline constexpr bool replayed(Kind v) {
  return v == Kind::PreDescent || v == Kind::Judge || v == Kind::Event;
}
}  // namespace record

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
    {"deep_band_as_written_lo_m", 2.27},
    {"deep_band_as_written_hi_m", 2.83},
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
    "current_ma",
    "crc",
};
// The flash log's header line.
inline constexpr const char* kFlashHeader = "company_number,profile_id,time_s,pressure_kpa,depth_m,phase,sensor_depth_m,seq,syringe_u,mission,kind,depth_top_m,depth_bottom_m,utc_ms,hil,current_ma,crc\r\n";
}  // namespace csv

// The float profile (contract float_profile): every field ESPA persists, in the order of its
// hash and of CONFIG_GET (docs/float-profile.md).
namespace profile {
inline constexpr uint16_t kVersion = 1;
enum class FieldType : uint8_t { F32, I32, Text };
struct Field {
  const char* name;
  FieldType type;
  double min;  // text: length bounds
  double max;
  double default_number;    // f32 / i32
  const char* default_text;  // text
  const char* unit;
  const char* group;
  const char* set_by;  // the command that writes it ("PROFILE_SET.<param>": that parameter)
  const char* choices;  // text: the values accepted, '|'-separated ("": any valid token)
  const char* effect;
};
inline constexpr Field kFields[] = {
    {"company", FieldType::Text, 1.0, 15.0, 0.0, "EX01", "", "company", "COMPANY_SET", "", "the MATE company number carried in every packet"},
    {"count", FieldType::I32, 1.0, 10.0, 2.0, "", "", "mission", "PROFILE_SET.count", "", "profiles flown by GO"},
    {"deep_bottom_m", FieldType::F32, 0.3, 5.0, 2.5, "", "m", "mission", "PROFILE_SET.deep_bottom_m", "", "deep hold target (bottom of the float)"},
    {"shallow_top_m", FieldType::F32, 0.0, 3.0, 0.4, "", "m", "mission", "PROFILE_SET.shallow_top_m", "", "shallow hold target (top of the float)"},
    {"tolerance_m", FieldType::F32, 0.005, 1.0, 0.33, "", "m", "mission", "PROFILE_SET.tolerance_m", "", "half-width of each hold band"},
    {"hold_s", FieldType::F32, 1.0, 600.0, 30.0, "", "s", "mission", "PROFILE_SET.hold_s", "", "length of each hold"},
    {"descent_timeout_s", FieldType::F32, 5.0, 900.0, 180.0, "", "s", "mission", "PROFILE_SET.descent_timeout_s", "", "descent plus deep hold timeout"},
    {"ascent_timeout_s", FieldType::F32, 5.0, 900.0, 120.0, "", "s", "mission", "PROFILE_SET.ascent_timeout_s", "", "ascent plus shallow hold timeout"},
    {"surface_offset_m", FieldType::F32, 0.0, 1.0, 0.1, "", "m", "surface", "SURFACE_OFFSET", "", "how far below the waterline the top rests while waiting for recovery"},
    {"controller", FieldType::Text, 1.0, 15.0, 0.0, "cascade", "", "controller", "CONTROLLER_SET", "cascade|pid", "the depth controller GO and the bench commands fly"},
    {"float_length_m", FieldType::F32, 0.3, 1.2, 0.6, "", "m", "geometry", "CASCADE_SET", "", "hull length top to bottom: turns the port depth into the judged top and bottom depths"},
    {"port_top_m", FieldType::F32, -0.1, 0.3, 0.02, "", "m", "geometry", "CASCADE_SET", "", "Bar02 port below the top of the float (negative: above it)"},
    {"port_zero_m", FieldType::F32, 0.0, 0.5, 0.018, "", "m", "geometry", "CASCADE_SET", "", "depth of the port while the surface zero is taken at boot (0: out of the water)"},
    {"water_kg_m3", FieldType::F32, 980.0, 1050.0, 997.0, "", "kg/m^3", "water", "CASCADE_SET", "", "water density the depth is computed with (fresh 995-999, World Championship salt ~1025)"},
    {"stroke_s", FieldType::F32, 7.9, 110.0, 15.7, "", "s", "stepper", "CASCADE_SET", "", "full syringe stroke time: the mission motor speed and the controller slew limit"},
    {"accel_steps_s2", FieldType::F32, 500.0, 50000.0, 6000.0, "", "steps/s^2", "stepper", "CASCADE_SET", "", "stepper acceleration during the mission"},
    {"kb_mps2", FieldType::F32, 0.005, 1.0, 0.07, "", "m/s^2", "controller", "CASCADE_SET", "", "acceleration of a full syringe stroke (rho g dV / (mass x 1.15)); the controller model"},
    {"drag_per_m", FieldType::F32, 0.0, 5.0, 0.65, "", "1/m", "controller", "CASCADE_SET", "", "quadratic drag per metre (1/2 rho C_d A / (mass x 1.15)); the controller model"},
    {"depth_sigma_m", FieldType::F32, 0.0002, 0.1, 0.003, "", "m", "controller", "CASCADE_SET", "", "estimator: depth noise"},
    {"accel_sigma", FieldType::F32, 0.0001, 1.0, 0.001, "", "", "controller", "CASCADE_SET", "", "estimator: unmodelled acceleration noise"},
    {"neutral_walk", FieldType::F32, 0.0, 0.05, 0.006, "", "", "controller", "CASCADE_SET", "", "estimator: drift of the neutral point"},
    {"neutral_initial", FieldType::F32, 0.0, 1.0, 0.5, "", "", "controller", "CASCADE_SET", "", "estimator: first guess of the neutral syringe position"},
    {"neutral_sigma", FieldType::F32, 0.001, 1.0, 0.3, "", "", "controller", "CASCADE_SET", "", "estimator: uncertainty of that first guess"},
    {"drag_sigma", FieldType::F32, 0.0, 2.0, 0.5, "", "", "controller", "CASCADE_SET", "", "estimator: first-guess uncertainty of the drag factor"},
    {"drag_walk", FieldType::F32, 0.0, 0.1, 0.002, "", "", "controller", "CASCADE_SET", "", "estimator: drift of the drag factor"},
    {"freeze_top_m", FieldType::F32, 0.0, 2.0, 0.3, "", "m", "controller", "CASCADE_SET", "", "estimator: neutral point frozen while the top is shallower than this"},
    {"latency_s", FieldType::F32, 0.0, 1.0, 0.1, "", "s", "controller", "CASCADE_SET", "", "state forecast before the guidance uses it"},
    {"v_max_mps", FieldType::F32, 0.01, 0.6, 0.13, "", "m/s", "controller", "CASCADE_SET", "", "guidance: cruise speed"},
    {"lambda_per_s", FieldType::F32, 0.01, 2.0, 0.25, "", "1/s", "controller", "CASCADE_SET", "", "guidance: braking rate (braking starts about v_max / lambda out)"},
    {"kw_per_s", FieldType::F32, 0.01, 5.0, 0.3, "", "1/s", "controller", "CASCADE_SET", "", "inner loop: velocity gain"},
    {"near_gain_per_s", FieldType::F32, 0.0, 2.0, 0.1, "", "1/s", "controller", "CASCADE_SET", "", "guidance: extra gain near the target"},
    {"near_band_m", FieldType::F32, 0.005, 1.0, 0.05, "", "m", "controller", "CASCADE_SET", "", "guidance: width of the near-target band"},
    {"stroke_ref_s", FieldType::F32, 2.0, 120.0, 15.7, "", "s", "controller", "CASCADE_SET", "", "gain scaling: reference stroke time"},
    {"kb_ref_mps2", FieldType::F32, 0.005, 1.0, 0.07, "", "m/s^2", "controller", "CASCADE_SET", "", "gain scaling: reference full-stroke acceleration"},
    {"jerk_scale_min", FieldType::F32, 0.1, 1.0, 0.4, "", "", "controller", "CASCADE_SET", "", "gain scaling: lower limit"},
    {"jerk_scale_max", FieldType::F32, 1.0, 2.0, 1.15, "", "", "controller", "CASCADE_SET", "", "gain scaling: upper limit"},
    {"u_min", FieldType::F32, 0.0, 1.0, 0.0, "", "", "controller", "CASCADE_SET", "", "lowest syringe position the controller commands"},
    {"u_max", FieldType::F32, 0.0, 1.0, 1.0, "", "", "controller", "CASCADE_SET", "", "highest syringe position the controller commands"},
    {"rise_offset_max", FieldType::F32, 0.05, 1.0, 0.3, "", "", "controller", "CASCADE_SET", "", "inner loop: at most this much lighter than neutral"},
    {"governor_m", FieldType::F32, 0.0, 1.0, 0.1, "", "m", "controller", "CASCADE_SET", "", "governor margin to the ice supervisor trip level (0: off)"},
    {"failsafe_heavy", FieldType::F32, 0.005, 0.5, 0.05, "", "", "controller", "CASCADE_SET", "", "fail-safe on invalid depth: this much heavier than neutral"},
    {"depth_timeout_s", FieldType::F32, 0.05, 10.0, 0.5, "", "s", "controller", "CASCADE_SET", "", "depth older than this is invalid (fail-safe)"},
    {"supervisor_on", FieldType::F32, 0.0, 1.0, 1.0, "", "", "controller", "CASCADE_SET", "", "ice-ceiling supervisor: 1 on, 0 off (bench comparisons only)"},
    {"ice_top_m", FieldType::F32, -1.0, 3.0, 0.0, "", "m", "controller", "CASCADE_SET", "", "supervisor: depth of the ice ceiling (top of the float)"},
    {"ice_margin_m", FieldType::F32, 0.0, 1.0, 0.15, "", "m", "controller", "CASCADE_SET", "", "supervisor: trip margin below the ice"},
    {"arm_top_m", FieldType::F32, 0.0, 3.0, 0.25, "", "m", "controller", "CASCADE_SET", "", "supervisor: armed while the top is deeper than this"},
    {"guard_authority", FieldType::F32, 0.1, 2.0, 0.8, "", "", "controller", "CASCADE_SET", "", "supervisor: share of the sink authority it counts on"},
    {"guard_rise_auth", FieldType::F32, 0.5, 5.0, 1.2, "", "", "controller", "CASCADE_SET", "", "supervisor: factor on the rise authority it assumes"},
    {"guard_drag", FieldType::F32, 0.0, 2.0, 0.5, "", "", "controller", "CASCADE_SET", "", "supervisor: share of the drag it counts on"},
    {"guard_b_margin", FieldType::F32, 0.0, 0.5, 0.02, "", "", "controller", "CASCADE_SET", "", "supervisor: neutral-point margin"},
    {"guard_stroke", FieldType::F32, 0.5, 5.0, 1.1, "", "", "controller", "CASCADE_SET", "", "supervisor: factor on the stroke time"},
    {"hull_diameter_m", FieldType::F32, 0.03, 0.5, 0.1, "", "m", "geometry", "CONFIG_SET", "", "outer hull diameter (records, fit and judges; the controller does not use it)"},
    {"syringe_ml", FieldType::F32, 2.0, 300.0, 60.0, "", "mL", "syringe", "CONFIG_SET", "", "volume of one syringe (two are fitted; records, fit and judges)"},
};
inline constexpr size_t kFieldCount = sizeof(kFields) / sizeof(kFields[0]);
}  // namespace profile

// The cascade controller's parameters (the profile's CASCADE_SET fields), for
// control/cascade_params.cpp: X(name, CascadeParams member, min, max, default).
#define FS_CASCADE_PARAMS(X) \
  X("float_length_m", float_length_m, 0.3f, 1.2f, 0.6f) \
  X("port_top_m", port_top_m, -0.1f, 0.3f, 0.02f) \
  X("port_zero_m", port_zero_m, 0.0f, 0.5f, 0.018f) \
  X("water_kg_m3", water_kg_m3, 980.0f, 1050.0f, 997.0f) \
  X("stroke_s", stroke_s, 7.9f, 110.0f, 15.7f) \
  X("accel_steps_s2", accel_steps_s2, 500.0f, 50000.0f, 6000.0f) \
  X("kb_mps2", kb_mps2, 0.005f, 1.0f, 0.07f) \
  X("drag_per_m", drag_per_m, 0.0f, 5.0f, 0.65f) \
  X("depth_sigma_m", depth_sigma_m, 0.0002f, 0.1f, 0.003f) \
  X("accel_sigma", accel_sigma, 0.0001f, 1.0f, 0.001f) \
  X("neutral_walk", neutral_walk, 0.0f, 0.05f, 0.006f) \
  X("neutral_initial", neutral_initial, 0.0f, 1.0f, 0.5f) \
  X("neutral_sigma", neutral_initial_sigma, 0.001f, 1.0f, 0.3f) \
  X("drag_sigma", drag_factor_sigma, 0.0f, 2.0f, 0.5f) \
  X("drag_walk", drag_factor_walk, 0.0f, 0.1f, 0.002f) \
  X("freeze_top_m", freeze_top_m, 0.0f, 2.0f, 0.3f) \
  X("latency_s", latency_s, 0.0f, 1.0f, 0.1f) \
  X("v_max_mps", v_max_mps, 0.01f, 0.6f, 0.13f) \
  X("lambda_per_s", lambda_per_s, 0.01f, 2.0f, 0.25f) \
  X("kw_per_s", kw_per_s, 0.01f, 5.0f, 0.3f) \
  X("near_gain_per_s", near_gain_per_s, 0.0f, 2.0f, 0.1f) \
  X("near_band_m", near_band_m, 0.005f, 1.0f, 0.05f) \
  X("stroke_ref_s", stroke_ref_s, 2.0f, 120.0f, 15.7f) \
  X("kb_ref_mps2", kb_ref_mps2, 0.005f, 1.0f, 0.07f) \
  X("jerk_scale_min", jerk_scale_min, 0.1f, 1.0f, 0.4f) \
  X("jerk_scale_max", jerk_scale_max, 1.0f, 2.0f, 1.15f) \
  X("u_min", u_min, 0.0f, 1.0f, 0.0f) \
  X("u_max", u_max, 0.0f, 1.0f, 1.0f) \
  X("rise_offset_max", rise_offset_max, 0.05f, 1.0f, 0.3f) \
  X("governor_m", governor_margin_m, 0.0f, 1.0f, 0.1f) \
  X("failsafe_heavy", failsafe_heavy, 0.005f, 0.5f, 0.05f) \
  X("depth_timeout_s", depth_timeout_s, 0.05f, 10.0f, 0.5f) \
  X("supervisor_on", supervisor_enabled, 0.0f, 1.0f, 1.0f) \
  X("ice_top_m", ice_top_m, -1.0f, 3.0f, 0.0f) \
  X("ice_margin_m", ice_margin_m, 0.0f, 1.0f, 0.15f) \
  X("arm_top_m", arm_top_m, 0.0f, 3.0f, 0.25f) \
  X("guard_authority", guard_authority, 0.1f, 2.0f, 0.8f) \
  X("guard_rise_auth", guard_rise_authority, 0.5f, 5.0f, 1.2f) \
  X("guard_drag", guard_drag, 0.0f, 2.0f, 0.5f) \
  X("guard_b_margin", guard_neutral_margin, 0.0f, 0.5f, 0.02f) \
  X("guard_stroke", guard_stroke_factor, 0.5f, 5.0f, 1.1f)

}  // namespace fs
// clang-format on
