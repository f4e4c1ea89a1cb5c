// ESPA's command cycle (seed "command cycle", without the reference's blocking loops):
//
//   Booting (BootJob) ------------------------------------------------> Idle
//   Idle --command--> validate --bad--> Error frame ("ERR refused NAME ..." at the station), stay Idle
//                        |ok (parameter ranges, then the table's precondition)
//                        v
//   AwaitingAck: ACK sent, commit only when the radio reports it Delivered within 1000 ms
//                        | delivered                     \ not delivered: not committed, logged
//                        v                                 -> Idle
//   Executing: the table says what commit does: an instant handler (InstantCommands) and back to
//              Idle, or its job ticks until done -> Idle (heartbeat at once, then every 500 ms)
//
// - Command 0 (ESPB's STATUS probe) is dropped on receipt: it never touches command state.
// - While awaiting or executing, other commands are ignored (logged); STOP (runs = stop) is
//   honoured at any moment: the job is aborted, the emergency stop latched, STOP_RECVD sent, Idle.
// - A retried frame (the same seq, command AND payload as the one being handled, or handled in the
//   last kDuplicateWindowMs) is re-acknowledged while it is pending or running, never executed twice.
//   The payload counts because ESPB restarts its seq at 1 after a reset: a new SYRINGE_SET with a
//   reused seq is a new command (ignored as busy, or executed when idle), never ACKed as a retry;
//   one that arrives while the old one still awaits its ACK supersedes it (the old ACK is
//   cancelled, the old command not committed), so no ACK can be taken for the wrong payload.
// - Commands whose reply is data (LISTENING(_FROM), SEND_PACKAGE) have no separate ACK: they commit
//   at once. Commands typed on ESPA's own console commit at once (the ACK is printed there).
// - Auto Mode: when armed and the link is confirmed lost (LinkWatch debounce), a mission of at most
//   two profiles starts without an ACK; it appends to the log, never wiping unsent data. One auto
//   mission per arming: re-armed by SWITCH_AUTO_MODE (on) or CLEAR_SD.
#pragma once

#include <cstdint>

#include "auto_mode.h"
#include "boot_job.h"
#include "console_commands.h"
#include "context.h"
#include "float_common.h"
#include "instant_commands.h"
#include "jobs.h"

namespace fs::espa {

class CommandCycle {
 public:
  CommandCycle(Context& ctx, Jobs& jobs, ConsoleCommands& console_commands)
      : ctx_(ctx),
        jobs_(jobs),
        console_commands_(console_commands),
        instant_(ctx, auto_),
        boot_(ctx, jobs.homing) {}

  // Starts the boot job (zeroing began in FloatApp::begin).
  void begin(uint32_t now_ms);
  // A command from ESPB (radio) or typed on ESPA's console.
  void handle(const CommandFrame& f, uint32_t now_ms, bool from_console);
  // The current state's work: the boot, heartbeats and Auto Mode, the ACK's delivery, the job.
  void tick(uint32_t now_ms);
  // "ERR <result> <subject> <detail>" on the console (protocol/error_line.h) and, for a command from
  // ESPB, an Error frame to the station carrying the same without "ERR ".
  void sendError(ErrResult result, const char* subject, const char* detail, bool from_console);
  // ESPB reached us: the link is up (Auto Mode's watch).
  void linkDelivered() { auto_.link_watch.delivered(); }

  const char* stateText() const;
  protocol::BusyState busyState() const;
  // What is running, for the console commands' refusals; nullptr when idle.
  const char* busyText() const;
  const CommandSpec* activeSpec() const { return active_spec_; }
  const Job* job() const { return job_; }
  bool missionRunning() const { return job_ == &jobs_.mission; }
  // The LED state of the cycle: the boot's or the job's own, white while an ACK is in flight;
  // false when idle (the float's own state decides then).
  bool ledState(LEDState& out) const;

 private:
  enum class State : uint8_t { Booting, Idle, AwaitingAck, Executing };

  void sendAck(const char* text, uint16_t seq, uint8_t flags_override, bool use_override);
  void sendHeartbeat(bool completion = false);
  void enterIdle(uint32_t now_ms);
  static bool sameFrame(const CommandFrame& a, const CommandFrame& b);
  bool isDuplicate(const CommandFrame& f, uint32_t now_ms) const;
  void remember(const CommandFrame& f, uint32_t now_ms);
  void handleStop(const CommandFrame& f, const CommandSpec& spec, uint32_t now_ms, bool from_console);
  void decide(uint16_t seq, bool committed);
  void traceCommit(const CommandSpec& spec, uint16_t seq);
  void commit(uint32_t now_ms);
  void startJob(Job& j, uint32_t now_ms);
  void startAutoMission(uint32_t now_ms);
  void executeUnasked();
  void tickIdle(uint32_t now_ms);
  void tickAwaitingAck(uint32_t now_ms);
  void watchHeartbeat();

  Context& ctx_;
  Jobs& jobs_;
  ConsoleCommands& console_commands_;
  AutoMode auto_;
  InstantCommands instant_;
  BootJob boot_;
  Job* job_ = nullptr;
  State state_ = State::Booting;

  CommandFrame active_{};
  const CommandSpec* active_spec_ = nullptr;
  uint32_t ack_ticket_ = 0;
  uint32_t first_ack_ticket_ = 0;  // a retried frame re-sends the ACK: either delivery commits
  // The last command from ESPB that was committed or dropped (heartbeats carry it, kFlagNotCommitted).
  uint16_t decided_seq_ = 0;
  bool decided_committed_ = true;
  uint32_t ack_sent_ms_ = 0;

  bool have_last_ = false;
  CommandFrame last_{};  // the last frame received from ESPB (seq != 0)
  uint32_t last_rx_ms_ = 0;

  uint32_t next_heartbeat_ms_ = 0;
  uint32_t hb_ticket_ = 0;
};

}  // namespace fs::espa
