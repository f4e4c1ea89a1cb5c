// generated — edit contract/float_contract.json, then `make contract` (tools/contract/gen.py)
// The command table and its typed parameter accessors. Included at the end of float_common.h
// (it needs CommandSpec and CommandFrame); include float_common.h, not this file.
#pragma once

// clang-format off
namespace fs {

inline constexpr CommandSpec kCommands[] = {
    {"GO",
     Cmd::Go,
     "GO_RECVD",
     0,
     {},
     "Run the two MATE vertical profiles (pre-descent packet first)",
     "Mission",
     "Start the mission now: the float dives and flies both profiles on its own",
     CommandReply::Ack,
     CommandRun::Job,
     JobId::Mission,
     true,
     Precondition::MotionAllowed},
    {"LISTENING",
     Cmd::Listening,
     "DATA_OR_STOP_DATA",
     0,
     {},
     "Replay the flash log as JSON data packets, then STOP_DATA",
     "Mission",
     "",
     CommandReply::Data,
     CommandRun::Job,
     JobId::Replay,
     false,
     Precondition::None},
    {"BALANCE",
     Cmd::Balance,
     "CMD3_RECVD",
     0,
     {},
     "Purge air: cycle the syringe until the float sinks (needs homing)",
     "Bench",
     "Cycle the syringe until the float sinks: it must be homed and in the water",
     CommandReply::Ack,
     CommandRun::Job,
     JobId::Balance,
     true,
     Precondition::Homed},
    {"CLEAR_SD",
     Cmd::ClearSd,
     "CMD4_RECVD",
     0,
     {},
     "Clear the flash CSV log and the legacy buffer",
     "Maintenance",
     "Erase the float's flash mission log: records not yet downloaded are lost",
     CommandReply::Ack,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::None},
    {"SWITCH_AUTO_MODE",
     Cmd::SwitchAutoMode,
     "SWITCH_AM_RECVD",
     0,
     {},
     "Toggle Auto Mode",
     "Mission",
     "",
     CommandReply::Ack,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::None},
    {"SEND_PACKAGE",
     Cmd::SendPackage,
     "JSON_LIVE_PACKET",
     0,
     {},
     "Send one live JSON snapshot",
     "Mission",
     "",
     CommandReply::LivePacket,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::None},
    {"TRY_UPLOAD",
     Cmd::TryUpload,
     "TRY_UPLOAD_RECVD",
     0,
     {},
     "Open the 5-minute OTA access point, then restore ESP-NOW",
     "Maintenance",
     "Open the OTA access point for 5 minutes: ESP-NOW is off meanwhile, so no command (not even STOP) reaches the float",
     CommandReply::Ack,
     CommandRun::Job,
     JobId::Ota,
     false,
     Precondition::OtaPortal},
    {"PARAMS",
     Cmd::Params,
     "CHNG_PARMS_RECVD",
     3,
     {{"kp", ParamKind::F32, 0, 0.0, 100.0, "1/m", ""}, {"ki", ParamKind::F32, 1, 0.0, 100.0, "1/(m*s)", ""}, {"kd", ParamKind::F32, 2, 0.0, 100.0, "s/m", ""}},
     "Set the PID gains (travel fraction per metre)",
     "Tuning",
     "",
     CommandReply::Ack,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::None},
    {"TEST_FREQ",
     Cmd::TestFreq,
     "TEST_FREQ_RECVD",
     1,
     {{"freq", ParamKind::U16, 0, 0.0, 65535.0, "steps/s", ""}},
     "Set the test-move speed, clamped to 10..1200 steps/s",
     "Bench",
     "",
     CommandReply::Ack,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::None},
    {"TEST_STEPS",
     Cmd::TestSteps,
     "TEST_STEPS_RECVD",
     1,
     {{"n", ParamKind::I32, 0, -2147483648.0, 2147483647.0, "steps", ""}},
     "Move the motor by n relative steps at the test speed",
     "Bench",
     "",
     CommandReply::Ack,
     CommandRun::Job,
     JobId::TestSteps,
     true,
     Precondition::MotionAllowed},
    {"DEBUG",
     Cmd::Debug,
     "DEBUG_MODE_RECVD",
     0,
     {},
     "Toggle debug forwarding",
     "Maintenance",
     "",
     CommandReply::Ack,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::None},
    {"HOME_MOTOR",
     Cmd::HomeMotor,
     "HOME_RECVD",
     0,
     {},
     "Run TOF homing",
     "Bench",
     "",
     CommandReply::Ack,
     CommandRun::Job,
     JobId::Homing,
     false,
     Precondition::None},
    {"STOP",
     Cmd::Stop,
     "STOP_RECVD",
     0,
     {},
     "Emergency stop: motor stopped, outputs off, back to idle",
     "Mission",
     "",
     CommandReply::Ack,
     CommandRun::Stop,
     JobId::None,
     false,
     Precondition::None},
    {"PARAMS_EXT",
     Cmd::ParamsExt,
     "CHNG_PID_EXT_RECVD",
     2,
     {{"period_ms", ParamKind::F32, 0, 20.0, 500.0, "ms", ""}, {"alpha_d", ParamKind::F32, 1, 0.05, 1.0, "", ""}},
     "Set the PID tick period and derivative filter coefficient",
     "Tuning",
     "",
     CommandReply::Ack,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::None},
    {"SYRINGE_SET",
     Cmd::SyringeSet,
     "SYRINGE_SET_RECVD",
     2,
     {{"u", ParamKind::F32, 0, 0.0, 1.0, "", ""}, {"dur_s", ParamKind::F32, 1, 0.5, 300.0, "s", ""}},
     "Bench: drive the syringe to u for dur_s seconds, logging depth (no PID)",
     "Bench",
     "",
     CommandReply::Ack,
     CommandRun::Job,
     JobId::SyringeSet,
     true,
     Precondition::MotionAllowed},
    {"PID_HOLD",
     Cmd::PidHold,
     "PID_HOLD_RECVD",
     2,
     {{"depth_m", ParamKind::F32, 0, 0.1, 5.0, "m", ""}, {"dur_s", ParamKind::F32, 1, 1.0, 600.0, "s", ""}},
     "Bench: hold depth_m (bottom reference) for dur_s seconds with the PID, logging at 5 Hz",
     "Bench",
     "",
     CommandReply::Ack,
     CommandRun::Job,
     JobId::PidHold,
     true,
     Precondition::MotionAllowed},
    {"PID_STEP",
     Cmd::PidStep,
     "PID_STEP_RECVD",
     1,
     {{"depth_m", ParamKind::F32, 0, 0.1, 5.0, "m", ""}},
     "Bench: PID step response to depth_m for up to 60 s, logging at 10 Hz",
     "Bench",
     "",
     CommandReply::Ack,
     CommandRun::Job,
     JobId::PidStep,
     true,
     Precondition::MotionAllowed},
    {"SURFACE_OFFSET",
     Cmd::SurfaceOffset,
     "SURFACE_OFF_RECVD",
     1,
     {{"m", ParamKind::F32, 0, 0.0, 1.0, "m", ""}},
     "Set how far below the waterline the top of the float rests when floating (persisted)",
     "Tuning",
     "",
     CommandReply::Ack,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::None},
    {"PROFILE_SET",
     Cmd::ProfileSet,
     "PROFILE_SET_RECVD",
     7,
     {{"count", ParamKind::I32, 0, 1.0, 10.0, "", ""}, {"deep_bottom_m", ParamKind::F32, 1, 0.3, 5.0, "m", ""}, {"shallow_top_m", ParamKind::F32, 2, 0.0, 3.0, "m", ""}, {"tolerance_m", ParamKind::F32, 3, 0.005, 1.0, "m", ""}, {"hold_s", ParamKind::F32, 4, 1.0, 600.0, "s", ""}, {"descent_timeout_s", ParamKind::F32, 5, 5.0, 900.0, "s", ""}, {"ascent_timeout_s", ParamKind::F32, 6, 5.0, 900.0, "s", ""}},
     "Set the mission profile (persisted); the shallow band must lie above the deep band",
     "Mission",
     "",
     CommandReply::Ack,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::ValidProfile},
    {"PROFILE_GET",
     Cmd::ProfileGet,
     "PROFILE_GET_RECVD",
     0,
     {},
     "Send the mission profile, company number and surface offset as one JSON packet",
     "Mission",
     "",
     CommandReply::Ack,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::None},
    {"TIME_SYNC",
     Cmd::TimeSync,
     "TIME_SYNC_RECVD",
     1,
     {{"unix_ms", ParamKind::U64, 0, 1577836800000.0, 4102444800000.0, "ms", ""}},
     "Set the float's UTC clock (packets then carry UTC)",
     "Mission",
     "",
     CommandReply::Ack,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::None},
    {"COMPANY_SET",
     Cmd::CompanySet,
     "COMPANY_SET_RECVD",
     1,
     {{"company", ParamKind::Text, 0, 1.0, 15.0, "", ""}},
     "Set the MATE company number carried in every packet (persisted)",
     "Mission",
     "",
     CommandReply::Ack,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::None},
    {"CONTROLLER_SET",
     Cmd::ControllerSet,
     "CONTROLLER_SET_RECVD",
     1,
     {{"name", ParamKind::Text, 0, 1.0, 15.0, "", "cascade|pid"}},
     "Choose the depth controller for GO and the bench commands: cascade (default) or pid (the seed's) (persisted)",
     "Tuning",
     "",
     CommandReply::Ack,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::ControllerName},
    {"LISTENING_FROM",
     Cmd::ListeningFrom,
     "DATA_OR_STOP_DATA",
     1,
     {{"from_seq", ParamKind::I32, 0, 1.0, 2147483647.0, "", ""}},
     "Resume a download: replay the flash log's records with seq >= from_seq, then STOP_DATA",
     "Mission",
     "",
     CommandReply::Data,
     CommandRun::Job,
     JobId::Replay,
     false,
     Precondition::None},
    {"CASCADE_SET",
     Cmd::CascadeSet,
     "CASCADE_SET_RECVD",
     2,
     {{"name", ParamKind::Text, 0, 1.0, 15.0, "", ""}, {"value", ParamKind::F32, 4, -1000000.0, 1000000.0, "", ""}},
     "Set one cascade-controller parameter by name; the float checks it against that parameter's own range (persisted in the float profile; CASCADE_TRY for a RAM-only try; CASCADE_GET lists names and ranges)",
     "Tuning",
     "",
     CommandReply::Ack,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::CascadeParam},
    {"CASCADE_GET",
     Cmd::CascadeGet,
     "CASCADE_GET_RECVD",
     0,
     {},
     "Send every cascade-controller parameter with its value and valid range as JSON packets",
     "Tuning",
     "",
     CommandReply::Ack,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::None},
    {"CONFIG_GET",
     Cmd::ConfigGet,
     "CONFIG_GET_RECVD",
     0,
     {},
     "Send the whole float profile as JSON packets, then its version, field count, hash and source",
     "Maintenance",
     "",
     CommandReply::Ack,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::None},
    {"CONFIG_SET",
     Cmd::ConfigSet,
     "CONFIG_SET_RECVD",
     2,
     {{"name", ParamKind::Text, 0, 1.0, 15.0, "", ""}, {"value", ParamKind::F32, 4, -1000000.0, 1000000.0, "", ""}},
     "Set one numeric float-profile field by name (not PROFILE_SET's), checked against its own range (persisted)",
     "Maintenance",
     "",
     CommandReply::Ack,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::ProfileField},
    {"CONFIG_RESET",
     Cmd::ConfigReset,
     "CONFIG_RESET_RECVD",
     0,
     {},
     "Factory reset: every float-profile field back to its default (persisted)",
     "Maintenance",
     "Reset the float profile to the factory defaults: the float forgets its geometry, water, mission profile and controller settings",
     CommandReply::Ack,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::None},
    {"CASCADE_TRY",
     Cmd::CascadeTry,
     "CASCADE_TRY_RECVD",
     2,
     {{"name", ParamKind::Text, 0, 1.0, 15.0, "", ""}, {"value", ParamKind::F32, 4, -1000000.0, 1000000.0, "", ""}},
     "Try one cascade-controller parameter in RAM only (lost at reboot; the profile hash then differs from the stored one)",
     "Tuning",
     "",
     CommandReply::Ack,
     CommandRun::Instant,
     JobId::None,
     false,
     Precondition::CascadeParam},
    {"POWER_TEST",
     Cmd::PowerTest,
     "POWER_TEST_RECVD",
     2,
     {{"wait_s", ParamKind::F32, 0, 2.0, 60.0, "s", ""}, {"stroke_u", ParamKind::F32, 1, 0.1, 0.9, "", ""}},
     "Bench (DOC-004 power figures): measure the current while waiting for wait_s, then while the syringe fills and empties over stroke_u at the mission speed (back where it started); reports SIG power lines",
     "Bench",
     "",
     CommandReply::Ack,
     CommandRun::Job,
     JobId::PowerTest,
     true,
     Precondition::MotionAllowed},
    {"LOG_FETCH",
     Cmd::LogFetch,
     "DATA_OR_STOP_DATA",
     1,
     {{"from_seq", ParamKind::I32, 0, 1.0, 2147483647.0, "", ""}},
     "Send the whole flash log from record seq from_seq on, the 1-Hz samples included (what the fit needs), as JSON data packets after DATA_TOTAL, then STOP_DATA; resumable by seq; the log's downloaded mark is left to LISTENING",
     "Mission",
     "",
     CommandReply::Data,
     CommandRun::Job,
     JobId::LogFetch,
     false,
     Precondition::None},
};
inline constexpr size_t kCommandCount = sizeof(kCommands) / sizeof(kCommands[0]);

// The commands whose handler is InstantCommands::on<Name>(const CommandFrame&).
#define FS_INSTANT_COMMANDS(X) \
  X(ClearSd) \
  X(SwitchAutoMode) \
  X(SendPackage) \
  X(Params) \
  X(TestFreq) \
  X(Debug) \
  X(ParamsExt) \
  X(SurfaceOffset) \
  X(ProfileSet) \
  X(ProfileGet) \
  X(TimeSync) \
  X(CompanySet) \
  X(ControllerSet) \
  X(CascadeSet) \
  X(CascadeGet) \
  X(ConfigGet) \
  X(ConfigSet) \
  X(ConfigReset) \
  X(CascadeTry)

// Typed parameters: args::<Name>::of(frame) reads each from the slot the table gives it.
namespace args {
struct Params {
  float kp;
  float ki;
  float kd;
  static Params of(const CommandFrame& f) {
    Params a{};
    a.kp = f.payload.f[0];
    a.ki = f.payload.f[1];
    a.kd = f.payload.f[2];
    return a;
  }
};
struct TestFreq {
  uint16_t freq;
  static TestFreq of(const CommandFrame& f) {
    TestFreq a{};
    a.freq = f.payload.u16[0];
    return a;
  }
};
struct TestSteps {
  int32_t n;
  static TestSteps of(const CommandFrame& f) {
    TestSteps a{};
    a.n = f.payload.i[0];
    return a;
  }
};
struct ParamsExt {
  float period_ms;
  float alpha_d;
  static ParamsExt of(const CommandFrame& f) {
    ParamsExt a{};
    a.period_ms = f.payload.f[0];
    a.alpha_d = f.payload.f[1];
    return a;
  }
};
struct SyringeSet {
  float u;
  float dur_s;
  static SyringeSet of(const CommandFrame& f) {
    SyringeSet a{};
    a.u = f.payload.f[0];
    a.dur_s = f.payload.f[1];
    return a;
  }
};
struct PidHold {
  float depth_m;
  float dur_s;
  static PidHold of(const CommandFrame& f) {
    PidHold a{};
    a.depth_m = f.payload.f[0];
    a.dur_s = f.payload.f[1];
    return a;
  }
};
struct PidStep {
  float depth_m;
  static PidStep of(const CommandFrame& f) {
    PidStep a{};
    a.depth_m = f.payload.f[0];
    return a;
  }
};
struct SurfaceOffset {
  float m;
  static SurfaceOffset of(const CommandFrame& f) {
    SurfaceOffset a{};
    a.m = f.payload.f[0];
    return a;
  }
};
struct ProfileSet {
  int32_t count;
  float deep_bottom_m;
  float shallow_top_m;
  float tolerance_m;
  float hold_s;
  float descent_timeout_s;
  float ascent_timeout_s;
  static ProfileSet of(const CommandFrame& f) {
    ProfileSet a{};
    a.count = f.payload.i[0];
    a.deep_bottom_m = f.payload.f[1];
    a.shallow_top_m = f.payload.f[2];
    a.tolerance_m = f.payload.f[3];
    a.hold_s = f.payload.f[4];
    a.descent_timeout_s = f.payload.f[5];
    a.ascent_timeout_s = f.payload.f[6];
    return a;
  }
};
struct TimeSync {
  uint64_t unix_ms;
  static TimeSync of(const CommandFrame& f) {
    TimeSync a{};
    a.unix_ms = f.payload.u64[0];
    return a;
  }
};
struct CompanySet {
  char company[16];
  static CompanySet of(const CommandFrame& f) {
    CompanySet a{};
    for (size_t k = 0; k + 1 < 16 && f.payload.text[0 + k] != '\0'; ++k)
      a.company[k] = f.payload.text[0 + k];
    return a;
  }
};
struct ControllerSet {
  char name[16];
  static ControllerSet of(const CommandFrame& f) {
    ControllerSet a{};
    for (size_t k = 0; k + 1 < 16 && f.payload.text[0 + k] != '\0'; ++k)
      a.name[k] = f.payload.text[0 + k];
    return a;
  }
};
struct ListeningFrom {
  int32_t from_seq;
  static ListeningFrom of(const CommandFrame& f) {
    ListeningFrom a{};
    a.from_seq = f.payload.i[0];
    return a;
  }
};
struct CascadeSet {
  char name[16];
  float value;
  static CascadeSet of(const CommandFrame& f) {
    CascadeSet a{};
    for (size_t k = 0; k + 1 < 16 && f.payload.text[0 + k] != '\0'; ++k)
      a.name[k] = f.payload.text[0 + k];
    a.value = f.payload.f[4];
    return a;
  }
};
struct ConfigSet {
  char name[16];
  float value;
  static ConfigSet of(const CommandFrame& f) {
    ConfigSet a{};
    for (size_t k = 0; k + 1 < 16 && f.payload.text[0 + k] != '\0'; ++k)
      a.name[k] = f.payload.text[0 + k];
    a.value = f.payload.f[4];
    return a;
  }
};
struct CascadeTry {
  char name[16];
  float value;
  static CascadeTry of(const CommandFrame& f) {
    CascadeTry a{};
    for (size_t k = 0; k + 1 < 16 && f.payload.text[0 + k] != '\0'; ++k)
      a.name[k] = f.payload.text[0 + k];
    a.value = f.payload.f[4];
    return a;
  }
};
struct PowerTest {
  float wait_s;
  float stroke_u;
  static PowerTest of(const CommandFrame& f) {
    PowerTest a{};
    a.wait_s = f.payload.f[0];
    a.stroke_u = f.payload.f[1];
    return a;
  }
};
struct LogFetch {
  int32_t from_seq;
  static LogFetch of(const CommandFrame& f) {
    LogFetch a{};
    a.from_seq = f.payload.i[0];
    return a;
  }
};
}  // namespace args

}  // namespace fs
// clang-format on
