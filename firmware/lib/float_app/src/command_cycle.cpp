#include "command_cycle.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "config.h"
#include "preconditions.h"
#include "protocol/command_line.h"
#include "protocol/error_line.h"
#include "protocol/params.h"
#include "protocol/safe_text.h"

namespace fs::espa {
namespace {

constexpr uint32_t kDuplicateWindowMs = 2000;

}  // namespace

void CommandCycle::begin(uint32_t now_ms) {
  state_ = State::Booting;
  boot_.start(active_, now_ms);
}

// ---- replies ----

void CommandCycle::sendAck(const char* text, uint16_t seq, uint8_t flags_override, bool use_override) {
  ReplyFrame f = ctx_.frame(ReplyKind::Ack, seq, text);
  f.flags |= kFlagExecuting;
  if (use_override) f.flags = flags_override;
  ack_ticket_ = ctx_.link.send(f, config::ACK_DELIVERY_TIMEOUT_MS, true);
}

void CommandCycle::sendError(ErrResult result, const char* subject, const char* detail, bool from_console) {
  char line[protocol::kErrorLen + 40];
  protocol::formatErrorLine(result, subject, detail, line, sizeof line);
  ctx_.consoleLine(line);
  // The frame carries the line without "ERR " (cut to a frame's text by ctx_.frame).
  if (!from_console)
    ctx_.link.send(ctx_.frame(ReplyKind::Error, 0, line + std::strlen(kErrPrefix)), 300, true);
}

// The periodic heartbeat yields to a busy queue; the one that announces completion does not.
void CommandCycle::sendHeartbeat(bool completion) {
  const bool data = ctx_.log.hasUnsentData();
  if (!completion && ctx_.link.queued() >= 4) return;
  ReplyFrame f = ctx_.frame(ReplyKind::Heartbeat, decided_seq_, data ? kFloatIdleWithData : kFloatIdle);
  if (!decided_committed_) f.flags |= kFlagNotCommitted;
  std::snprintf(f.text + kHeartbeatCfgOffset, sizeof f.text - kHeartbeatCfgOffset, "CFG %08lx",
                static_cast<unsigned long>(ctx_.profile_hash));
  if (ctx_.battery_ma_valid)
    std::snprintf(f.text + kHeartbeatCurrentOffset, sizeof f.text - kHeartbeatCurrentOffset, "MA %ld",
                  std::lround(ctx_.battery_ma));
  std::snprintf(f.text + kHeartbeatContractOffset, sizeof f.text - kHeartbeatContractOffset, "CT %s",
                kContractHash);
  hb_ticket_ = ctx_.link.send(f, 0, false);
}

void CommandCycle::enterIdle(uint32_t now_ms) {
  state_ = State::Idle;
  job_ = nullptr;
  active_spec_ = nullptr;
  ctx_.executing = false;
  jobs_.mission.setAuto(false);
  sendHeartbeat(true);
  next_heartbeat_ms_ = now_ms + config::HEARTBEAT_PERIOD_MS;
}

// ---- commands ----

// A retry is the same frame byte for byte: seq, command and every parameter.
bool CommandCycle::sameFrame(const CommandFrame& a, const CommandFrame& b) {
  return a.seq != 0 && std::memcmp(&a, &b, sizeof a) == 0;
}

bool CommandCycle::isDuplicate(const CommandFrame& f, uint32_t now_ms) const {
  return have_last_ && sameFrame(f, last_) && now_ms - last_rx_ms_ < kDuplicateWindowMs;
}

void CommandCycle::remember(const CommandFrame& f, uint32_t now_ms) {
  if (f.seq == 0) return;  // console commands carry no seq
  have_last_ = true;
  last_ = f;
  last_rx_ms_ = now_ms;
}

const char* CommandCycle::stateText() const {
  switch (state_) {
    case State::Booting:
      return "booting";
    case State::AwaitingAck:
      return "awaiting the ACK of";
    case State::Executing:
      return "executing";
    case State::Idle:
      return "idle";
  }
  return "?";
}

protocol::BusyState CommandCycle::busyState() const {
  return state_ == State::Booting ? protocol::BusyState::Booting
                                  : (state_ == State::AwaitingAck ? protocol::BusyState::AwaitingAck
                                                                  : protocol::BusyState::Executing);
}

const char* CommandCycle::busyText() const {
  if (job_ != nullptr) return job_->name();
  if (state_ != State::Idle) return active_spec_ != nullptr ? active_spec_->name : stateText();
  return nullptr;
}

void CommandCycle::handleStop(const CommandFrame& f, const CommandSpec& spec, uint32_t now_ms,
                              bool from_console) {
  const bool dup = isDuplicate(f, now_ms);
  remember(f, now_ms);
  const char* was =
      job_ != nullptr ? job_->name() : (active_spec_ != nullptr ? active_spec_->name : stateText());
  if (job_ != nullptr) job_->abort(now_ms);
  job_ = nullptr;
  console_commands_.stop();
  if (state_ == State::AwaitingAck) {
    // The command waiting for its ACK's delivery is dropped: its ACK must not go out later.
    ctx_.link.cancel(ack_ticket_);
    ctx_.link.cancel(first_ack_ticket_);
    decide(active_.seq, false);
  }
  ctx_.motion.emergencyStop("remote stop");
  if (from_console) {
    ctx_.consoleLine(spec.ack);
  } else {
    sendAck(spec.ack, f.seq, 0, false);
  }
  if (!dup) {
    traceCommit(spec, f.seq);
    decide(f.seq, true);
    ctx_.event("STOP: emergency stop latched (was %s); motion blocked until HOME_MOTOR or BALANCE", was);
  }
  ack_ticket_ = first_ack_ticket_ = 0;  // STOP is not gated on delivery: it has already happened
  enterIdle(now_ms);
}

void CommandCycle::handle(const CommandFrame& f, uint32_t now_ms, bool from_console) {
  if (f.command == static_cast<uint8_t>(Cmd::Probe)) return;  // link probe: never touches state
  const CommandSpec* spec = findCommand(static_cast<Cmd>(f.command));
  if (spec == nullptr) {
    char msg[64];
    std::snprintf(msg, sizeof msg, "unknown command number %u", static_cast<unsigned>(f.command));
    sendError(ErrResult::BadLine, nullptr, msg, from_console);
    return;
  }
  if (spec->runs == CommandRun::Stop) {
    handleStop(f, *spec, now_ms, from_console);
    return;
  }
  const bool reply_is_data = spec->reply != CommandReply::Ack;
  if (state_ == State::AwaitingAck && f.seq == active_.seq && f.command == active_.command &&
      !sameFrame(f, active_)) {
    // ESPB restarted and reused the seq: its ACK (still being retried) would be taken for the new
    // command's. Nobody was told the old one was accepted, so it is dropped uncommitted.
    ctx_.link.cancel(ack_ticket_);
    ctx_.link.cancel(first_ack_ticket_);
    ctx_.event(
        "%s (seq %u) superseded before its ACK was delivered (a new payload with its seq): not "
        "committed",
        active_spec_->name, static_cast<unsigned>(f.seq));
    ctx_.signalNotCommitted(active_spec_->name, f.seq, protocol::NotCommittedWhy::Superseded, true);
    enterIdle(now_ms);
  }
  if (state_ != State::Idle) {
    const bool same = active_spec_ != nullptr && sameFrame(f, active_);
    if (same) {
      if (!reply_is_data) sendAck(spec->ack, f.seq, 0, false);
      if (state_ == State::Executing) ack_ticket_ = 0;
      ctx_.event("retried %s (seq %u) re-acknowledged, not executed again", spec->name,
                 static_cast<unsigned>(f.seq));
      return;
    }
    const char* what = job_ != nullptr ? job_->name() : (active_spec_ != nullptr ? active_spec_->name : "");
    ctx_.event("busy: ignored %s while %s %s", spec->name, stateText(), what);
    ctx_.signalBusy(spec->name, busyState(), what);
    return;
  }
  if (isDuplicate(f, now_ms)) {
    ctx_.event("retried %s (seq %u) already handled, ignored", spec->name, static_cast<unsigned>(f.seq));
    return;
  }
  remember(f, now_ms);
  char err[200];
  if (!protocol::checkParamRanges(f, *spec, err, sizeof err) ||
      !preconditionHolds(ctx_, *spec, f, err, sizeof err)) {
    sendError(ErrResult::Refused, spec->name, err, from_console);
    return;
  }
  active_ = f;
  active_spec_ = spec;
  ctx_.executing = true;
  if (from_console) {
    if (!reply_is_data) ctx_.consoleLine(spec->ack);
    commit(now_ms);
    return;
  }
  if (reply_is_data) {
    commit(now_ms);
    return;
  }
  state_ = State::AwaitingAck;
  ack_sent_ms_ = now_ms;
  if (spec->number == Cmd::SwitchAutoMode) {
    // The ACK carries the Auto Mode state it commits, so ESPB's mirror is right at once.
    sendAck(spec->ack, f.seq, static_cast<uint8_t>((ctx_.flags() ^ kFlagAutoMode) | kFlagExecuting), true);
  } else {
    sendAck(spec->ack, f.seq, 0, false);
  }
  first_ack_ticket_ = ack_ticket_;
}

// Console only (no radio traffic): the audit trail that bench/faults.py counts executions with.
void CommandCycle::decide(uint16_t seq, bool committed) {
  if (seq == 0) return;  // console commands: ESPB never printed an ACK for them
  decided_seq_ = seq;
  decided_committed_ = committed;
}

void CommandCycle::traceCommit(const CommandSpec& spec, uint16_t seq) {
  char trace[48];
  std::snprintf(trace, sizeof trace, "# commit %s seq %u", spec.name, static_cast<unsigned>(seq));
  ctx_.consoleLine(trace);
}

// The ACK was delivered (or the reply is data): the command is committed; the table says what runs.
void CommandCycle::commit(uint32_t now_ms) {
  state_ = State::Executing;
  decide(active_.seq, true);
  traceCommit(*active_spec_, active_.seq);
  if (Job* j = jobs_.find(active_spec_->job)) {
    startJob(*j, now_ms);  // GO's mission is not autonomous: enterIdle() cleared that
    return;
  }
  instant_.apply(*active_spec_, active_);
  enterIdle(now_ms);
}

void CommandCycle::startJob(Job& j, uint32_t now_ms) {
  job_ = &j;
  job_->start(active_, now_ms);
}

void CommandCycle::startAutoMission(uint32_t now_ms) {
  auto_.mission_done = true;
  if (!ctx_.motion.motionAllowed()) {
    ctx_.event("Auto Mode: link lost but motion is blocked (%s): no mission",
               ctx_.motion.homed() ? ctx_.motion.latchReason() : "not homed");
    return;
  }
  ctx_.event("Auto Mode: no link for %lu s (%d heartbeats failed): mission starts without an ACK",
             static_cast<unsigned long>(LinkWatch::kLossMs / 1000), auto_.link_watch.misses());
  executeUnasked();
  jobs_.mission.setAuto(true);
  startJob(jobs_.mission, now_ms);
}

// A mission ESPA starts by itself (Auto Mode, a resume after a reset): executing GO with no ACK.
void CommandCycle::executeUnasked() {
  active_ = CommandFrame{};
  active_.version = kProtocolVersion;
  active_.command = static_cast<uint8_t>(Cmd::Go);
  active_spec_ = findCommand(Cmd::Go);
  ctx_.executing = true;
  state_ = State::Executing;
}

// ---- ticking ----

void CommandCycle::watchHeartbeat() {
  if (hb_ticket_ == 0) return;
  const TxStatus s = ctx_.link.status(hb_ticket_);
  if (s == TxStatus::Pending) return;
  if (s == TxStatus::Delivered) {
    auto_.link_watch.delivered();
  } else {
    auto_.link_watch.failed(ctx_.now_ms);
  }
  hb_ticket_ = 0;
}

void CommandCycle::tickIdle(uint32_t now_ms) {
  watchHeartbeat();
  if (ctx_.settings.auto_mode && auto_.link_watch.lost() && !auto_.mission_done) {
    startAutoMission(now_ms);
    return;
  }
  if (static_cast<int32_t>(now_ms - next_heartbeat_ms_) >= 0) {
    sendHeartbeat();
    next_heartbeat_ms_ = now_ms + config::HEARTBEAT_PERIOD_MS;
  }
}

void CommandCycle::tickAwaitingAck(uint32_t now_ms) {
  // The first ACK and the latest re-ACK of a retried frame: either one delivered commits.
  const TxStatus s = ctx_.link.status(ack_ticket_);
  const TxStatus s0 = first_ack_ticket_ != ack_ticket_ ? ctx_.link.status(first_ack_ticket_) : s;
  if (s == TxStatus::Delivered || s0 == TxStatus::Delivered) {
    commit(now_ms);
  } else if ((s != TxStatus::Pending && s0 != TxStatus::Pending) ||
             now_ms - ack_sent_ms_ > config::ACK_DELIVERY_TIMEOUT_MS) {
    // Console only: ESPB may have printed the ACK, so it says "not committed" itself, from the
    // heartbeats' flag (once, and in step with the ACK it printed).
    char line[96];
    std::snprintf(line, sizeof line, "# %s not committed: its ACK was not delivered within %lu ms",
                  active_spec_->name, static_cast<unsigned long>(config::ACK_DELIVERY_TIMEOUT_MS));
    ctx_.consoleLine(line);
    ctx_.signalNotCommitted(active_spec_->name, active_.seq, protocol::NotCommittedWhy::AckUndelivered,
                            false);
    // An ACK still queued behind other frames must not go out after this decision.
    ctx_.link.cancel(ack_ticket_);
    ctx_.link.cancel(first_ack_ticket_);
    decide(active_.seq, false);
    enterIdle(now_ms);
  }
}

void CommandCycle::tick(uint32_t now_ms) {
  switch (state_) {
    case State::Booting:
      if (!boot_.tick(now_ms)) break;
      if (boot_.resumeMission()) {
        executeUnasked();
        job_ = &jobs_.mission;
        jobs_.mission.resume(boot_.checkpoint(), now_ms);
      } else {
        enterIdle(now_ms);
      }
      break;
    case State::Idle:
      tickIdle(now_ms);
      break;
    case State::AwaitingAck:
      tickAwaitingAck(now_ms);
      break;
    case State::Executing:
      if (job_ != nullptr && job_->tick(now_ms)) enterIdle(now_ms);
      break;
  }
}

bool CommandCycle::ledState(LEDState& out) const {
  if (state_ == State::Booting) {
    out = boot_.led();
  } else if (job_ != nullptr) {
    out = job_->led();
  } else if (state_ == State::AwaitingAck) {
    out = LEDState::COMMUNICATION;
  } else {
    return false;
  }
  return true;
}

}  // namespace fs::espa
