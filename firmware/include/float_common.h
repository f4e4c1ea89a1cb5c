// Shared protocol of ESPA (float), ESPB (bridge) and the station: the command table's types, the
// fixed-size ESP-NOW frames and the lookups. Portable C++17, no Arduino.h.
//
// Rules:
// - The facts (command numbers, parameters and ranges, replies, behaviour, MATE rules, CSV columns)
//   live in contract/float_contract.json; tools/contract/gen.py writes contract_gen.h (constants,
//   the Cmd numbers) and commands_gen.h (kCommands, args::<Name>), and the station's and the
//   dashboard's copies. tests/integration/test_protocol_table.py checks that all three agree.
// - Frames carry a protocol version byte and are accepted only with their exact size.
#pragma once

#include <cstddef>
#include <cstdint>

#include "contract_gen.h"

namespace fs {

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
  const char* effect;   // one line, for docs/commands.md and /docs
  const char* group;    // where the dashboard's panel lists it: Mission, Tuning, Bench or Maintenance
  const char* confirm;  // what a person must agree to before it is sent ("" = no confirmation)
  // Behaviour (contract "command_fields"): ESPA's command cycle dispatches on these.
  CommandReply reply;         // Ack: ACK-gated commit; Data / LivePacket: the data is the reply
  CommandRun runs;            // Instant handler, a Job, or the STOP path
  JobId job;                  // the job it runs as (JobId::None unless runs == Job)
  bool motion;                // moves the float (drives the syringe against the water)
  Precondition precondition;  // checked before the ACK, after the parameter ranges
};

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
// Heartbeats: after the idle text's NUL, at this offset, "CFG <8 hex>" (NUL-terminated): the hash of
// the float profile ESPA flies (float_app float_profile.h). ESPB shows it in STATUS; an older ESPB
// reads only the text before the NUL.
inline constexpr size_t kHeartbeatCfgOffset = 32;
// Heartbeats: at this offset, "MA <integer>" (NUL-terminated): the float's current draw in mA (INA219),
// when it has a reading. ESPB shows it in STATUS (` | CURRENT: <mA>`); an older ESPB ignores it.
inline constexpr size_t kHeartbeatCurrentOffset = 48;
// Heartbeats: at this offset, "CT <8 hex>" (NUL-terminated): the contract hash ESPA was built from
// (kContractHash). ESPB shows it in STATUS (` | CONTRACT <bridge's>/<float's>`) so the station sees a
// float, bridge and station of different releases; an older ESPB ignores it.
inline constexpr size_t kHeartbeatContractOffset = 64;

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

#include "commands_gen.h"  // kCommands and args::<Name>: they need the types above
