// ESPA's command cycle (seed "command cycle", without the reference's blocking loops):
//
//   Idle --command--> validate --bad--> Error frame ("ERR float: ..." at the station), stay Idle
//                        |ok
//                        v
//   AwaitingAck: ACK sent, commit only when the radio reports it Delivered within 1000 ms
//                        | delivered                     \ not delivered: not committed, logged
//                        v                                 -> Idle
//   Executing: the job ticks until done -> Idle (heartbeat at once, then every 500 ms)
//
// - Command 0 (ESPB's STATUS probe) is dropped on receipt: it never touches command state.
// - While awaiting or executing, other commands are ignored (logged); STOP is honoured at any
//   moment: the job is aborted, the emergency stop latched, STOP_RECVD sent, back to Idle.
// - A retried frame (the same seq, command AND payload as the one being handled, or handled in the
//   last kDuplicateWindowMs) is re-acknowledged while it is pending or running, never executed twice.
//   The payload counts because ESPB restarts its seq at 1 after a reset: a new SYRINGE_SET with a
//   reused seq is a new command (ignored as busy, or executed when idle), never ACKed as a retry;
//   one that arrives while the old one still awaits its ACK supersedes it (the old ACK is
//   cancelled, the old command not committed), so no ACK can be taken for the wrong payload.
// - LISTENING(_FROM) and SEND_PACKAGE have no separate ACK: the data is the reply, so they commit at
//   once.
// - Commands typed on ESPA's own console commit at once (the ACK is printed there).
// - Auto Mode: when armed and the link is confirmed lost (LinkWatch debounce), a mission of at most
//   two profiles starts without an ACK; it appends to the log, never wiping unsent data. One auto
//   mission per arming: re-armed by SWITCH_AUTO_MODE (on) or CLEAR_SD.
// - Boot: one second of surface zeroing, then homing. Unless the pressure shows the float under water
//   (boot_state.h): then the stored surface zero is kept, the syringe position is taken from the TOF
//   without a homing stroke (homing ends at u = 0: a blind rise into the ice), and a checkpointed
//   mission resumes; with none, the float parks slightly heavy on the bottom.
#include "float_app/float_app.h"

#include <cstdio>
#include <cstring>
#include <initializer_list>

#include "balance_job.h"
#include "bench_jobs.h"
#include "config.h"
#include "console_commands.h"
#include "context.h"
#include "float_common.h"
#include "homing_job.h"
#include "led_state.h"
#include "link_watch.h"
#include "mission_job.h"
#include "ota_job.h"
#include "packets.h"
#include "protocol/command_line.h"
#include "protocol/line_assembler.h"
#include "protocol/params.h"
#include "protocol/safe_text.h"
#include "replay_job.h"

namespace fs::espa {
namespace {

constexpr uint32_t kDuplicateWindowMs = 2000;
constexpr uint32_t kBatteryPeriodMs = 1000;

enum class Cycle : uint8_t { Booting, Idle, AwaitingAck, Executing };

// Commands whose reply is data: no ACK, committed on receipt.
bool replyIsData(Cmd c) {
  return c == Cmd::Listening || c == Cmd::ListeningFrom || c == Cmd::SendPackage;
}

bool needsMotion(Cmd c) {
  return c == Cmd::Go || c == Cmd::TestSteps || c == Cmd::SyringeSet || c == Cmd::PidHold ||
         c == Cmd::PidStep;
}

float f32(const CommandFrame& f, int slot) {
  return f.payload.f[slot];
}

}  // namespace

struct FloatApp::Impl {
  explicit Impl(const FloatHardware& hw)
      : ctx(hw),
        mission(ctx),
        replay(ctx),
        homing(ctx),
        balance(ctx),
        test_steps(ctx),
        syringe(ctx),
        pid_hold(ctx, false),
        pid_step(ctx, true),
        ota(ctx),
        console_commands(ctx) {}

  Context ctx;
  MissionJob mission;
  ReplayJob replay;
  HomingJob homing;
  BalanceJob balance;
  TestStepsJob test_steps;
  SyringeSetJob syringe;
  PidBenchJob pid_hold;
  PidBenchJob pid_step;
  OtaJob ota;
  ConsoleCommands console_commands;  // SIM_* (HIL) and DUMP_LOG, console only
  Job* job = nullptr;

  Cycle cycle = Cycle::Booting;
  bool boot_zeroing = true;
  bool underwater_boot = false;
  bool resume_mission = false;
  MissionCheckpoint checkpoint;

  CommandFrame active{};
  const CommandSpec* active_spec = nullptr;
  uint32_t ack_ticket = 0;
  uint32_t first_ack_ticket = 0;  // a retried frame re-sends the ACK: either delivery commits
  // The last command from ESPB that was committed or dropped (heartbeats carry it, kFlagNotCommitted).
  uint16_t decided_seq = 0;
  bool decided_committed = true;
  uint32_t ack_sent_ms = 0;

  bool have_last = false;
  CommandFrame last{};  // the last frame received from ESPB (seq != 0)
  uint32_t last_rx_ms = 0;

  uint32_t next_heartbeat_ms = 0;
  uint32_t hb_ticket = 0;
  LinkWatch link_watch;
  bool auto_mission_done = false;

  uint32_t last_battery_ms = 0;
  bool battery_read = false;
  protocol::LineAssembler console_lines;

  // ---- replies ----
  void sendAck(const char* text, uint16_t seq, uint8_t flags_override, bool use_override) {
    ReplyFrame f = ctx.frame(ReplyKind::Ack, seq, text);
    f.flags |= kFlagExecuting;
    if (use_override) f.flags = flags_override;
    ack_ticket = ctx.link.send(f, config::ACK_DELIVERY_TIMEOUT_MS, true);
  }

  void sendError(const char* text, bool from_console) {
    char line[protocol::kErrorLen + 8];
    std::snprintf(line, sizeof line, "ERR %s", text);
    protocol::replaceControlChars(line);
    ctx.consoleLine(line);
    if (!from_console) ctx.link.send(ctx.frame(ReplyKind::Error, 0, text), 300, true);
  }

  // The periodic heartbeat yields to a busy queue; the one that announces completion does not.
  void sendHeartbeat(bool completion = false) {
    const bool data = ctx.log.hasUnsentData();
    if (!completion && ctx.link.queued() >= 4) return;
    ReplyFrame f = ctx.frame(ReplyKind::Heartbeat, decided_seq, data ? kFloatIdleWithData : kFloatIdle);
    if (!decided_committed) f.flags |= kFlagNotCommitted;
    hb_ticket = ctx.link.send(f, 0, false);
  }

  void enterIdle(uint32_t now_ms) {
    cycle = Cycle::Idle;
    job = nullptr;
    active_spec = nullptr;
    ctx.executing = false;
    mission.setAuto(false);
    sendHeartbeat(true);
    next_heartbeat_ms = now_ms + config::HEARTBEAT_PERIOD_MS;
  }

  // ---- commands ----
  // A retry is the same frame byte for byte: seq, command and every parameter.
  static bool sameFrame(const CommandFrame& a, const CommandFrame& b) {
    return a.seq != 0 && std::memcmp(&a, &b, sizeof a) == 0;
  }

  bool isDuplicate(const CommandFrame& f, uint32_t now_ms) const {
    return have_last && sameFrame(f, last) && now_ms - last_rx_ms < kDuplicateWindowMs;
  }

  void remember(const CommandFrame& f, uint32_t now_ms) {
    if (f.seq == 0) return;  // console commands carry no seq
    have_last = true;
    last = f;
    last_rx_ms = now_ms;
  }

  protocol::BusyState busyState() const {
    return cycle == Cycle::Booting ? protocol::BusyState::Booting
                                   : (cycle == Cycle::AwaitingAck ? protocol::BusyState::AwaitingAck
                                                                  : protocol::BusyState::Executing);
  }

  const char* stateText() const {
    switch (cycle) {
      case Cycle::Booting:
        return "booting";
      case Cycle::AwaitingAck:
        return "awaiting the ACK of";
      case Cycle::Executing:
        return "executing";
      case Cycle::Idle:
        return "idle";
    }
    return "?";
  }

  void handleStop(const CommandFrame& f, const CommandSpec& spec, uint32_t now_ms, bool from_console) {
    const bool dup = isDuplicate(f, now_ms);
    remember(f, now_ms);
    const char* was =
        job != nullptr ? job->name() : (active_spec != nullptr ? active_spec->name : stateText());
    if (job != nullptr) job->abort(now_ms);
    job = nullptr;
    console_commands.stop();
    if (cycle == Cycle::AwaitingAck) {
      // The command waiting for its ACK's delivery is dropped: its ACK must not go out later.
      ctx.link.cancel(ack_ticket);
      ctx.link.cancel(first_ack_ticket);
      decide(active.seq, false);
    }
    ctx.motion.emergencyStop("remote stop");
    if (from_console) {
      ctx.consoleLine(spec.ack);
    } else {
      sendAck(spec.ack, f.seq, 0, false);
    }
    if (!dup) {
      traceCommit(spec, f.seq);
      decide(f.seq, true);
      ctx.event("STOP: emergency stop latched (was %s); motion blocked until HOME_MOTOR or BALANCE", was);
    }
    ack_ticket = first_ack_ticket = 0;  // STOP is not gated on delivery: it has already happened
    enterIdle(now_ms);
  }

  void handleCommand(const CommandFrame& f, uint32_t now_ms, bool from_console) {
    if (f.command == static_cast<uint8_t>(Cmd::Probe)) return;  // link probe: never touches state
    const CommandSpec* spec = findCommand(static_cast<Cmd>(f.command));
    if (spec == nullptr) {
      char msg[64];
      std::snprintf(msg, sizeof msg, "unknown command number %u", static_cast<unsigned>(f.command));
      sendError(msg, from_console);
      return;
    }
    if (spec->number == Cmd::Stop) {
      handleStop(f, *spec, now_ms, from_console);
      return;
    }
    if (cycle == Cycle::AwaitingAck && f.seq == active.seq && f.command == active.command &&
        !sameFrame(f, active)) {
      // ESPB restarted and reused the seq: its ACK (still being retried) would be taken for the new
      // command's. Nobody was told the old one was accepted, so it is dropped uncommitted.
      ctx.link.cancel(ack_ticket);
      ctx.link.cancel(first_ack_ticket);
      ctx.event(
          "%s (seq %u) superseded before its ACK was delivered (a new payload with its seq): not "
          "committed",
          active_spec->name, static_cast<unsigned>(f.seq));
      ctx.signalNotCommitted(active_spec->name, f.seq, protocol::NotCommittedWhy::Superseded, true);
      enterIdle(now_ms);
    }
    if (cycle != Cycle::Idle) {
      const bool same = active_spec != nullptr && sameFrame(f, active);
      if (same) {
        if (!replyIsData(spec->number)) sendAck(spec->ack, f.seq, 0, false);
        if (cycle == Cycle::Executing) ack_ticket = 0;
        ctx.event("retried %s (seq %u) re-acknowledged, not executed again", spec->name,
                  static_cast<unsigned>(f.seq));
        return;
      }
      const char* what = job != nullptr ? job->name() : (active_spec != nullptr ? active_spec->name : "");
      ctx.event("busy: ignored %s while %s %s", spec->name, stateText(), what);
      ctx.signalBusy(spec->name, busyState(), what);
      return;
    }
    if (isDuplicate(f, now_ms)) {
      ctx.event("retried %s (seq %u) already handled, ignored", spec->name, static_cast<unsigned>(f.seq));
      return;
    }
    remember(f, now_ms);
    char err[200];
    if (!protocol::checkParamRanges(f, *spec, err, sizeof err) || !precondition(*spec, f, err, sizeof err)) {
      sendError(err, from_console);
      return;
    }
    active = f;
    active_spec = spec;
    ctx.executing = true;
    if (from_console) {
      if (!replyIsData(spec->number)) ctx.consoleLine(spec->ack);
      commit(now_ms);
      return;
    }
    if (replyIsData(spec->number)) {
      commit(now_ms);
      return;
    }
    cycle = Cycle::AwaitingAck;
    ack_sent_ms = now_ms;
    if (spec->number == Cmd::SwitchAutoMode) {
      // The ACK carries the Auto Mode state it commits, so ESPB's mirror is right at once.
      sendAck(spec->ack, f.seq, static_cast<uint8_t>((ctx.flags() ^ kFlagAutoMode) | kFlagExecuting), true);
    } else {
      sendAck(spec->ack, f.seq, 0, false);
    }
    first_ack_ticket = ack_ticket;
  }

  bool precondition(const CommandSpec& spec, const CommandFrame& f, char* err, size_t cap) {
    if (needsMotion(spec.number)) {
      if (!ctx.motion.homed()) {
        std::snprintf(err, cap, "%s refused: the syringe is not homed; send HOME_MOTOR first", spec.name);
        return false;
      }
      if (ctx.motion.latched()) {
        std::snprintf(err, cap, "%s refused: emergency stop latched (%s); send HOME_MOTOR first", spec.name,
                      ctx.motion.latchReason());
        return false;
      }
    }
    switch (spec.number) {
      case Cmd::Balance:
        if (!ctx.motion.homed()) {
          std::snprintf(err, cap, "BALANCE refused: Balance: homing required (send HOME_MOTOR first)");
          return false;
        }
        return true;
      case Cmd::TryUpload:
        if (ctx.hw.ota == nullptr) {
          std::snprintf(err, cap, "TRY_UPLOAD not available: this build has no OTA portal");
          return false;
        }
        return true;
      case Cmd::ControllerSet: {
        char name[16];
        protocol::paramText(f, spec.params[0], name, sizeof name);
        if (std::strcmp(name, "pid") != 0 && std::strcmp(name, "cascade") != 0) {
          std::snprintf(err, cap, "CONTROLLER_SET name=\"%s\" unknown (valid: pid, cascade)", name);
          return false;
        }
        return true;
      }
      case Cmd::CascadeSet: {
        // Checked on a copy: nothing changes unless the ACK is delivered and the command commits.
        char name[16];
        protocol::paramText(f, spec.params[0], name, sizeof name);
        const control::CascadeParamSpec* p = control::findCascadeParam(name);
        if (p == nullptr) {
          std::snprintf(err, cap, "CASCADE_SET name=\"%s\" unknown (CASCADE_GET lists the names)", name);
          return false;
        }
        control::CascadeParams next = ctx.cascade.params();
        next.*(p->field) = f32(f, 4);
        char why[kReplyTextLen];
        if (!control::validateCascadeParams(next, why, sizeof why)) {
          // Bounded: an -O3 build (-Werror) proves the reply text cannot hold the longest reason.
          std::snprintf(err, cap, "CASCADE_SET refused: %.160s", why);
          return false;
        }
        return true;
      }
      case Cmd::ProfileSet: {
        const MissionProfile p = profileFrom(f);
        char why[160];
        if (!checkProfile(p, why, sizeof why)) {
          std::snprintf(err, cap, "PROFILE_SET refused: %s", why);
          return false;
        }
        return true;
      }
      default:
        return true;
    }
  }

  static MissionProfile profileFrom(const CommandFrame& f) {
    return MissionProfile{f.payload.i[0], f32(f, 1), f32(f, 2), f32(f, 3), f32(f, 4), f32(f, 5), f32(f, 6)};
  }

  // Console only (no radio traffic): the audit trail that bench/faults.py counts executions with.
  void decide(uint16_t seq, bool committed) {
    if (seq == 0) return;  // console commands: ESPB never printed an ACK for them
    decided_seq = seq;
    decided_committed = committed;
  }

  void traceCommit(const CommandSpec& spec, uint16_t seq) {
    char trace[48];
    std::snprintf(trace, sizeof trace, "# commit %s seq %u", spec.name, static_cast<unsigned>(seq));
    ctx.consoleLine(trace);
  }

  // The ACK was delivered (or the reply is data): the command is committed.
  void commit(uint32_t now_ms) {
    cycle = Cycle::Executing;
    const CommandFrame& f = active;
    decide(f.seq, true);
    traceCommit(*active_spec, f.seq);
    switch (active_spec->number) {
      case Cmd::Go:
        mission.setAuto(false);
        startJob(mission, now_ms);
        return;
      case Cmd::Listening:
      case Cmd::ListeningFrom:
        startJob(replay, now_ms);
        return;
      case Cmd::HomeMotor:
        startJob(homing, now_ms);
        return;
      case Cmd::Balance:
        startJob(balance, now_ms);
        return;
      case Cmd::TestSteps:
        startJob(test_steps, now_ms);
        return;
      case Cmd::SyringeSet:
        startJob(syringe, now_ms);
        return;
      case Cmd::PidHold:
        startJob(pid_hold, now_ms);
        return;
      case Cmd::PidStep:
        startJob(pid_step, now_ms);
        return;
      case Cmd::TryUpload:
        startJob(ota, now_ms);
        return;
      default:
        applyInstant(f);
        enterIdle(now_ms);
        return;
    }
  }

  void applyInstant(const CommandFrame& f) {
    switch (active_spec->number) {
      case Cmd::ClearSd:
        ctx.log.clear();
        auto_mission_done = false;
        ctx.event("CLEAR_SD: flash log %s cleared (this firmware has no legacy EEPROM buffer)",
                  ctx.log.path());
        return;
      case Cmd::SwitchAutoMode:
        ctx.settings.auto_mode = !ctx.settings.auto_mode;
        if (ctx.settings.auto_mode) auto_mission_done = false;
        link_watch.reset();
        ctx.event("Auto Mode %s (a mission starts after %lu s without link, at most %d profiles)",
                  ctx.settings.auto_mode ? "on" : "off",
                  static_cast<unsigned long>(LinkWatch::kLossMs / 1000), MissionJob::kAutoMaxProfiles);
        return;
      case Cmd::SendPackage: {
        char json[kReplyTextLen];
        formatLivePacket(ctx, "live", json, sizeof json);
        ctx.sendData(json, 300);
        return;
      }
      case Cmd::Params:
        ctx.pid.setGains(f32(f, 0), f32(f, 1), f32(f, 2));
        ctx.event("PID gains kp=%.4f ki=%.4f kd=%.4f", static_cast<double>(f32(f, 0)),
                  static_cast<double>(f32(f, 1)), static_cast<double>(f32(f, 2)));
        return;
      case Cmd::TestFreq: {
        const uint32_t asked = f.payload.u16[0];
        uint32_t hz = asked < config::TEST_FREQ_MIN ? config::TEST_FREQ_MIN : asked;
        if (hz > config::TEST_FREQ_MAX) hz = config::TEST_FREQ_MAX;
        ctx.settings.test_freq_hz = static_cast<uint16_t>(hz);
        if (hz != asked) {
          ctx.event("TEST_FREQ %lu clamped to %lu steps/s (valid %lu..%lu)",
                    static_cast<unsigned long>(asked), static_cast<unsigned long>(hz),
                    static_cast<unsigned long>(config::TEST_FREQ_MIN),
                    static_cast<unsigned long>(config::TEST_FREQ_MAX));
        } else {
          ctx.event("TEST_FREQ %lu steps/s", static_cast<unsigned long>(hz));
        }
        return;
      }
      case Cmd::Debug:
        ctx.settings.debug = !ctx.settings.debug;
        ctx.event("debug forwarding %s", ctx.settings.debug ? "on" : "off");
        return;
      case Cmd::ParamsExt:
        ctx.pid.setExt(static_cast<uint16_t>(f32(f, 0) + 0.5f), f32(f, 1));
        ctx.event("PID period %u ms, alpha_d %.3f", static_cast<unsigned>(ctx.pid.params().period_ms),
                  static_cast<double>(f32(f, 1)));
        return;
      case Cmd::SurfaceOffset:
        ctx.settings.surface_offset_m = f32(f, 0);
        ctx.event("Surface target offset set to %.3f m (until reboot)", static_cast<double>(f32(f, 0)));
        return;
      case Cmd::ProfileSet: {
        ctx.settings.profile = profileFrom(f);
        const bool saved = ctx.settings.saveProfile(ctx.hw.settings);
        ctx.event(
            "Profile config %s: %ld profile(s), deep %.3f m bottom, shallow %.3f m top, tol %.3f, hold %.1f "
            "s, "
            "timeouts %.0f/%.0f s",
            saved ? "saved" : "set (NOT persisted)", static_cast<long>(ctx.settings.profile.count),
            static_cast<double>(ctx.settings.profile.deep_bottom_m),
            static_cast<double>(ctx.settings.profile.shallow_top_m),
            static_cast<double>(ctx.settings.profile.tolerance_m),
            static_cast<double>(ctx.settings.profile.hold_s),
            static_cast<double>(ctx.settings.profile.descent_timeout_s),
            static_cast<double>(ctx.settings.profile.ascent_timeout_s));
        return;
      }
      case Cmd::ProfileGet: {
        const MissionProfile& p = ctx.settings.profile;
        char json[320];                                 // ~230 characters in practice; the frame holds 239
        char company[2 * sizeof ctx.settings.company];  // validated on set and load; escaped anyway
        protocol::jsonEscape(ctx.settings.company, company, sizeof company);
        // A 15-character company with the widest values needs 242: then the build constant
        // float_length_m is left out rather than the packet cut (which would not be JSON).
        for (const bool with_length : {true, false}) {
          char length[32] = "";
          if (with_length)
            std::snprintf(length, sizeof length, ",\"float_length_m\":%.3f", config::FLOAT_LENGTH_M);
          const int n = std::snprintf(
              json, sizeof json,
              "{\"type\":\"profile\",\"count\":%ld,\"deep_bottom_m\":%.3f,\"shallow_top_m\":%.3f,"
              "\"tolerance_m\":%.3f,\"hold_s\":%.1f,\"descent_timeout_s\":%.1f,\"ascent_timeout_s\":%.1f,"
              "\"surface_offset_m\":%.3f,\"company_number\":\"%s\"%s}",
              static_cast<long>(p.count), static_cast<double>(p.deep_bottom_m),
              static_cast<double>(p.shallow_top_m), static_cast<double>(p.tolerance_m),
              static_cast<double>(p.hold_s), static_cast<double>(p.descent_timeout_s),
              static_cast<double>(p.ascent_timeout_s), static_cast<double>(ctx.settings.surface_offset_m),
              company, length);
          if (n > 0 && static_cast<size_t>(n) < kReplyTextLen) break;
        }
        ctx.sendData(json, 300);
        return;
      }
      case Cmd::TimeSync: {
        uint64_t unix_ms = 0;
        std::memcpy(&unix_ms, &f.payload, sizeof unix_ms);
        ctx.settings.time_synced = true;
        ctx.settings.sync_unix_ms = unix_ms;
        ctx.settings.sync_local_ms = ctx.now_ms;
        char t[24];
        ctx.timeText(t, sizeof t);
        ctx.event("TIME_SYNC: %s (unix_ms %llu)", t, static_cast<unsigned long long>(unix_ms));
        return;
      }
      case Cmd::ControllerSet: {
        char name[16];
        protocol::paramText(f, active_spec->params[0], name, sizeof name);
        ctx.selectController(name);
        const bool saved = ctx.settings.saveController(ctx.hw.settings);
        ctx.event("depth controller %s%s", ctx.controller().name(), saved ? " (saved)" : " (NOT persisted)");
        return;
      }
      case Cmd::CascadeSet: {
        char name[16];
        protocol::paramText(f, active_spec->params[0], name, sizeof name);
        char why[kReplyTextLen];
        if (!ctx.cascade.setParam(name, f32(f, 4), why, sizeof why)) {
          ctx.event("CASCADE_SET %s not applied: %s", name, why);  // validated before the ACK
        } else {
          ctx.applyFloatConfig();
          ctx.event("cascade %s=%.6g", name, static_cast<double>(f32(f, 4)));
        }
        return;
      }
      case Cmd::CascadeGet: {
        // Data packets (paced and retried like any data) rather than 27 log lines, which would
        // overflow the radio queue: {"type":"cascade_params","part":k,"params":{"name":[value,min,max],...}}.
        std::size_t count = 0;
        const control::CascadeParamSpec* specs = control::cascadeParamSpecs(count);
        const control::CascadeParams& now = ctx.cascade.params();
        char json[kReplyTextLen];
        int part = 0;
        std::size_t i = 0;
        while (i < count) {
          int n = std::snprintf(json, sizeof json, "{\"type\":\"cascade_params\",\"part\":%d,\"params\":{",
                                ++part);
          bool first = true;
          while (i < count) {
            char entry[96];
            const int m = std::snprintf(entry, sizeof entry, "%s\"%s\":[%.6g,%.6g,%.6g]", first ? "" : ",",
                                        specs[i].name, static_cast<double>(now.*(specs[i].field)),
                                        static_cast<double>(specs[i].min), static_cast<double>(specs[i].max));
            if (n + m + 3 > static_cast<int>(sizeof json) - 1) break;  // "}}" and the NUL must fit
            std::memcpy(json + n, entry, static_cast<std::size_t>(m) + 1);
            n += m;
            first = false;
            ++i;
          }
          std::snprintf(json + n, sizeof json - static_cast<std::size_t>(n), "}}");
          ctx.sendData(json, 2000);
        }
        return;
      }
      case Cmd::CompanySet: {
        protocol::paramText(f, active_spec->params[0], ctx.settings.company, sizeof ctx.settings.company);
        const bool saved = ctx.settings.saveCompany(ctx.hw.settings);
        ctx.event("company number %s%s", ctx.settings.company, saved ? " (saved)" : " (NOT persisted)");
        return;
      }
      default:
        return;
    }
  }

  void startJob(Job& j, uint32_t now_ms) {
    job = &j;
    job->start(active, now_ms);
  }

  void startAutoMission(uint32_t now_ms) {
    auto_mission_done = true;
    if (!ctx.motion.motionAllowed()) {
      ctx.event("Auto Mode: link lost but motion is blocked (%s): no mission",
                ctx.motion.homed() ? ctx.motion.latchReason() : "not homed");
      return;
    }
    ctx.event("Auto Mode: no link for %lu s (%d heartbeats failed): mission starts without an ACK",
              static_cast<unsigned long>(LinkWatch::kLossMs / 1000), link_watch.misses());
    executeUnasked();
    mission.setAuto(true);
    startJob(mission, now_ms);
  }

  // A mission ESPA starts by itself (Auto Mode, a resume after a reset): executing GO with no ACK.
  void executeUnasked() {
    active = CommandFrame{};
    active.version = kProtocolVersion;
    active.command = static_cast<uint8_t>(Cmd::Go);
    active_spec = findCommand(Cmd::Go);
    ctx.executing = true;
    cycle = Cycle::Executing;
  }

  // ---- boot ----
  // After the zeroing second: at the surface (home as usual) or under water (no homing stroke).
  void decideBoot(uint32_t now_ms) {
    const bool in_mission = ctx.boot_state.checkpoint(checkpoint);
    const float stored = in_mission ? checkpoint.zero_mbar : ctx.boot_state.surfaceZeroMbar();
    const float measured = ctx.depth.zeroMbar();
    const bool have_pressure = !ctx.depth.zeroFromDefault();
    const float excess = measured - stored;
    underwater_boot =
        have_pressure && stored > 0 && excess > (in_mission ? kSubmergedInMissionMbar : kSubmergedMbar);
    if (underwater_boot) {
      ctx.depth.useZero(stored);
      resume_mission = in_mission;
      ctx.event(
          "boot under water: %.1f mbar is %.0f mbar above the surface zero %.1f (top ~%.2f m)%s: no "
          "homing stroke (it ends at u=0, a blind rise); syringe position from the TOF",
          static_cast<double>(measured), static_cast<double>(excess), static_cast<double>(stored),
          static_cast<double>(excess * 100.0 / (config::WATER_DENSITY_FRESH * config::GRAVITY) -
                              config::FLOAT_TOP_TO_SENSOR_M),
          in_mission ? ", mission in flight" : "");
      ctx.motion.startTofFix(now_ms);
      return;
    }
    if (in_mission) {
      ctx.event(
          "mission %u was interrupted by a reset at the surface: not resumed (its rows stay in the log; "
          "GO starts the next one)",
          static_cast<unsigned>(checkpoint.mission));
      ctx.boot_state.clearCheckpoint();
    }
    if (have_pressure) ctx.boot_state.saveSurfaceZero(measured);
    ctx.event("boot: surface zero %.1f mbar%s", static_cast<double>(measured),
              have_pressure ? "" : " (no valid pressure: default)");
    homing.start(active, now_ms);
  }

  void afterUnderwaterFix(uint32_t now_ms) {
    if (!ctx.motion.homed()) {
      ctx.event(
          "boot under water: no TOF reading, syringe position unknown: motion blocked, the syringe "
          "stays where it is (HOME_MOTOR once on deck)");
      ctx.signalSafeAction(protocol::SafeAction::MotionBlocked, "boot_under_water", -1.0f, false);
      ctx.boot_state.clearCheckpoint();
      enterIdle(now_ms);
      return;
    }
    if (resume_mission) {
      executeUnasked();
      job = &mission;
      mission.resume(checkpoint, now_ms);
      return;
    }
    const float u = ctx.safeSinkU();
    const bool moved = ctx.motion.moveToU(u);
    ctx.event(
        "boot under water with no mission in flight: safe park, syringe to u=%.2f (slightly heavy): "
        "the float settles on the bottom",
        static_cast<double>(u));
    ctx.signalSafeAction(protocol::SafeAction::Park, "boot_under_water", u, moved);
    enterIdle(now_ms);
  }

  // Transitions outside a mission are reported here; a mission also logs and answers them.
  void reportSensorEvents() {
    const SensorEvents& ev = ctx.sensor_events;
    if (!ev.any()) return;
    const SensorWatch& w = ctx.sensors;
    if (ev.depth_lost)
      ctx.event("Bar02 fault: %s: depth not trusted (in a mission: slow sink, u=%.2f)", w.depthFault(),
                static_cast<double>(ctx.safeSinkU()));
    if (ev.depth_back) ctx.event("Bar02 healthy again: depth trusted");
    if (ev.tof_lost)
      ctx.event(
          "TOF lost: %d reads failed in a row; the guard is blind, moves stay within the counted stroke",
          ctx.motion.tofMisses());
    if (ev.tof_back) ctx.event("TOF back");
    if (ev.battery_low)
      ctx.event("battery low: %u mV below %u mV for %lu s%s", static_cast<unsigned>(w.batteryLowMv()),
                static_cast<unsigned>(config::BATT_THRESH_MV),
                static_cast<unsigned long>(SensorWatch::kBatteryLowMs / 1000),
                job == &mission ? ": mission ends in a safe park" : "");
  }

  // ---- ticking ----
  void receive(uint32_t now_ms) {
    uint8_t buf[64];
    for (;;) {
      const size_t n = ctx.hil_radio.receive(buf, sizeof buf);  // the real radio unless HIL holds it off
      if (n == 0) return;
      CommandFrame f;
      if (!decodeCommandFrame(buf, n, f)) {
        char line[80];
        std::snprintf(line, sizeof line, "# dropped a malformed command frame (%zu bytes)", n);
        ctx.consoleLine(line);
        continue;
      }
      link_watch.delivered();  // ESPB reached us: the link is up
      handleCommand(f, now_ms, false);
    }
  }

  void readConsole(uint32_t now_ms) {
    char buf[32];
    for (;;) {
      const size_t n = ctx.hw.console.read(buf, sizeof buf);
      if (n == 0) return;
      for (size_t i = 0; i < n; ++i) {
        if (!console_lines.push(buf[i])) continue;
        if (console_commands.handle(console_lines.line(), console_lines.length(), now_ms, busyText()))
          continue;
        const protocol::ParsedLine p =
            protocol::parseCommandLine(console_lines.line(), console_lines.length());
        if (p.kind == protocol::LineKind::Error) {
          sendError(p.error, true);
        } else if (p.kind == protocol::LineKind::Status) {
          char line[200];
          std::snprintf(
              line, sizeof line,
              "# ESPA %s%s%s | homed %s | latched %s | u %.3f | bottom %.2f m | log %lu rows%s%s",
              stateText(), active_spec != nullptr ? " " : "", active_spec != nullptr ? active_spec->name : "",
              ctx.motion.homed() ? "yes" : "no", ctx.motion.latched() ? ctx.motion.latchReason() : "no",
              static_cast<double>(ctx.motion.uActual()), static_cast<double>(ctx.depth.latest().bottom_m),
              static_cast<unsigned long>(ctx.log.recordCount()), ctx.log.hasUnsentData() ? " unsent" : "",
              ctx.hil.active() ? " | HIL: depth SIMULATED" : "");
          ctx.consoleLine(line);
        } else if (p.kind == protocol::LineKind::Command) {
          handleCommand(p.frame, now_ms, true);
        }
      }
    }
  }

  // What is running, for the console commands' refusals; nullptr when idle.
  const char* busyText() const {
    if (job != nullptr) return job->name();
    if (cycle != Cycle::Idle) return active_spec != nullptr ? active_spec->name : stateText();
    return nullptr;
  }

  // HIL: the simulated float is held at the surface until something moves the syringe.
  void releaseHilPool() {
    if (!ctx.hil.active() || job == nullptr) return;
    if (job == &mission || job == &pid_hold || job == &pid_step || job == &syringe || job == &balance ||
        job == &test_steps)
      ctx.hil.release();
  }

  void readBattery(uint32_t now_ms) {
    if (battery_read && now_ms - last_battery_ms < kBatteryPeriodMs) return;
    battery_read = true;
    last_battery_ms = now_ms;
    uint16_t mv = 0;
    if (ctx.hw.battery.readMillivolts(mv)) ctx.battery_mv = mv;
  }

  void watchHeartbeat() {
    if (hb_ticket == 0) return;
    const TxStatus s = ctx.link.status(hb_ticket);
    if (s == TxStatus::Pending) return;
    if (s == TxStatus::Delivered) {
      link_watch.delivered();
    } else {
      link_watch.failed(ctx.now_ms);
    }
    hb_ticket = 0;
  }

  LEDState ledState() const {
    if (cycle == Cycle::Booting) return boot_zeroing ? LEDState::INIT : LEDState::HOMING;
    if (job == &ota) return LEDState::OTA_MODE;
    if (job == &homing) return LEDState::HOMING;
    if (cycle == Cycle::AwaitingAck) return LEDState::COMMUNICATION;
    if (job == &mission) {
      return mission.sequencer().phase() == mission::Phase::SurfaceWait ? LEDState::PROFILE
                                                                        : LEDState::PID_CONTROL;
    }
    if (job == &pid_hold || job == &pid_step) return LEDState::PID_CONTROL;
    if (job == &balance || job == &test_steps || job == &syringe) return LEDState::MOTOR_MOVING;
    if (job != nullptr) return LEDState::COMMUNICATION;
    if (ctx.motion.latched() || !ctx.motion.homed()) return LEDState::ERROR;
    if (ctx.battery_mv != 0 && ctx.battery_mv < config::BATT_THRESH_MV) return LEDState::LOW_BATTERY;
    if (ctx.log.hasUnsentData()) return LEDState::IDLE_WITH_DATA;
    if (ctx.settings.auto_mode) return LEDState::AUTO_MODE;
    return LEDState::IDLE;
  }

  void tick(uint32_t now_ms) {
    ctx.now_ms = now_ms;
    readBattery(now_ms);
    ctx.hil.advance(now_ms, ctx.hw.stepper.position());
    ctx.depth.update(now_ms);
    ctx.guard_event = ctx.motion.tick(now_ms);
    if (ctx.guard_event == GuardEvent::TooFar) {
      ctx.event("emergency stop: %s", ctx.motion.latchReason());
    }
    ctx.sensor_events =
        ctx.sensors.update(now_ms, ctx.depth.latest(), ctx.motion.tofMisses(), ctx.battery_mv);
    reportSensorEvents();
    receive(now_ms);
    readConsole(now_ms);

    switch (cycle) {
      case Cycle::Booting:
        if (boot_zeroing) {
          if (!ctx.depth.zeroing()) {
            boot_zeroing = false;
            decideBoot(now_ms);
          }
        } else if (homing.tick(now_ms)) {
          if (underwater_boot) {
            afterUnderwaterFix(now_ms);
          } else {
            enterIdle(now_ms);
          }
        }
        break;
      case Cycle::Idle:
        watchHeartbeat();
        if (ctx.settings.auto_mode && link_watch.lost() && !auto_mission_done) {
          startAutoMission(now_ms);
          break;
        }
        if (static_cast<int32_t>(now_ms - next_heartbeat_ms) >= 0) {
          sendHeartbeat();
          next_heartbeat_ms = now_ms + config::HEARTBEAT_PERIOD_MS;
        }
        break;
      case Cycle::AwaitingAck: {
        // The first ACK and the latest re-ACK of a retried frame: either one delivered commits.
        const TxStatus s = ctx.link.status(ack_ticket);
        const TxStatus s0 = first_ack_ticket != ack_ticket ? ctx.link.status(first_ack_ticket) : s;
        if (s == TxStatus::Delivered || s0 == TxStatus::Delivered) {
          commit(now_ms);
        } else if ((s != TxStatus::Pending && s0 != TxStatus::Pending) ||
                   now_ms - ack_sent_ms > config::ACK_DELIVERY_TIMEOUT_MS) {
          // Console only: ESPB may have printed the ACK, so it says "not committed" itself, from the
          // heartbeats' flag (once, and in step with the ACK it printed).
          char line[96];
          std::snprintf(line, sizeof line, "# %s not committed: its ACK was not delivered within %lu ms",
                        active_spec->name, static_cast<unsigned long>(config::ACK_DELIVERY_TIMEOUT_MS));
          ctx.consoleLine(line);
          ctx.signalNotCommitted(active_spec->name, active.seq, protocol::NotCommittedWhy::AckUndelivered,
                                 false);
          // An ACK still queued behind other frames must not go out after this decision.
          ctx.link.cancel(ack_ticket);
          ctx.link.cancel(first_ack_ticket);
          decide(active.seq, false);
          enterIdle(now_ms);
        }
        break;
      }
      case Cycle::Executing:
        if (job != nullptr && job->tick(now_ms)) enterIdle(now_ms);
        break;
    }
    releaseHilPool();
    console_commands.tick(now_ms);
    Rgb c = ledColour(ledState(), now_ms);
    if (ctx.hil.active()) c = withHilMark(c, now_ms);
    ctx.hw.led.set(c.r, c.g, c.b);
    ctx.link.tick(now_ms);
  }
};

FloatApp::FloatApp(const FloatHardware& hw) : impl_(new Impl(hw)) {}
FloatApp::~FloatApp() {
  delete impl_;
}

void FloatApp::begin(uint32_t now_ms) {
  Context& ctx = impl_->ctx;
  ctx.now_ms = now_ms;
  ctx.settings.load(ctx.hw.settings);
  if (!ctx.selectController(ctx.settings.controller)) ctx.selectController("pid");
  ctx.log.begin();
  ctx.motion.begin();
  ctx.depth.beginZeroing(now_ms);
  ctx.event("ESPA boot: protocol %u, company %s, controller %s, log %lu record(s)%s%s",
            static_cast<unsigned>(kProtocolVersion), ctx.settings.company, ctx.controller().name(),
            static_cast<unsigned long>(ctx.log.recordCount()), ctx.log.hasUnsentData() ? ", unsent data" : "",
            ctx.log.tornRows() > 0 ? ", torn row skipped" : "");
  impl_->cycle = Cycle::Booting;
  ctx.executing = true;
}

void FloatApp::tick(uint32_t now_ms) {
  impl_->tick(now_ms);
}

bool FloatApp::missionHoldsOver() const {
  const mission::Sequencer& seq = impl_->mission.sequencer();
  return seq.phase() == mission::Phase::SurfaceWait || seq.phase() == mission::Phase::Done;
}

}  // namespace fs::espa
