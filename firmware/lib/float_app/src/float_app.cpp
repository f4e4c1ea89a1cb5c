// ESPA's application: each tick reads the sensors and the battery, feeds received frames and console
// lines to the command cycle (command_cycle.h), runs it, and shows the state on the LED. The parts:
//   command_cycle   ACK gating, dedupe, STOP, Auto Mode; dispatches from the command table
//   preconditions   what is checked before an ACK (the table's precondition names)
//   instant_commands / instant_json   the commands applied at commit, and their JSON replies
//   jobs, boot_job  the commands that run over time, and the boot decision as a job
//   console_status  the console's STATUS line
#include "float_app/float_app.h"

#include <cstdio>

#include "command_cycle.h"
#include "config.h"
#include "console_commands.h"
#include "console_status.h"
#include "context.h"
#include "float_common.h"
#include "jobs.h"
#include "led_state.h"
#include "protocol/command_line.h"
#include "protocol/line_assembler.h"

namespace fs::espa {
namespace {

constexpr uint32_t kBatteryPeriodMs = 1000;

}  // namespace

struct FloatApp::Impl {
  explicit Impl(const FloatHardware& hw)
      : ctx(hw), jobs(ctx), console_commands(ctx), cycle(ctx, jobs, console_commands) {}

  Context ctx;
  Jobs jobs;
  ConsoleCommands console_commands;  // SIM_* (HIL) and DUMP_LOG, console only
  CommandCycle cycle;

  uint32_t last_battery_ms = 0;
  bool battery_read = false;
  protocol::LineAssembler console_lines;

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
                cycle.missionRunning() ? ": mission ends in a safe park" : "");
  }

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
      cycle.linkDelivered();  // ESPB reached us: the link is up
      cycle.handle(f, now_ms, false);
    }
  }

  void readConsole(uint32_t now_ms) {
    char buf[32];
    for (;;) {
      const size_t n = ctx.hw.console.read(buf, sizeof buf);
      if (n == 0) return;
      for (size_t i = 0; i < n; ++i) {
        if (!console_lines.push(buf[i])) continue;
        if (console_commands.handle(console_lines.line(), console_lines.length(), now_ms, cycle.busyText()))
          continue;
        const protocol::ParsedLine p =
            protocol::parseCommandLine(console_lines.line(), console_lines.length());
        if (p.kind == protocol::LineKind::Error) {
          cycle.sendError(ErrResult::BadLine, p.subject, p.error, true);
        } else if (p.kind == protocol::LineKind::Status) {
          char line[200];
          formatConsoleStatus(ctx, cycle.stateText(), cycle.activeSpec(), line, sizeof line);
          ctx.consoleLine(line);
        } else if (p.kind == protocol::LineKind::Command) {
          cycle.handle(p.frame, now_ms, true);
        }
      }
    }
  }

  // HIL: the simulated float is held at the surface until a command that moves the float runs.
  void releaseHilPool() {
    if (!ctx.hil.active() || cycle.job() == nullptr) return;
    const CommandSpec* spec = cycle.activeSpec();
    if (spec != nullptr && spec->motion) ctx.hil.release();
  }

  void readBattery(uint32_t now_ms) {
    if (battery_read && now_ms - last_battery_ms < kBatteryPeriodMs) return;
    battery_read = true;
    last_battery_ms = now_ms;
    uint16_t mv = 0;
    if (ctx.hw.battery.readMillivolts(mv)) ctx.battery_mv = mv;
    float ma = 0.0f;
    if (ctx.hw.battery.readMilliamps(ma)) {
      ctx.battery_ma = ma;
      ctx.battery_ma_valid = true;
    }
  }

  // The cycle's (boot, job, ACK in flight), else the float's own state.
  LEDState ledState() const {
    LEDState s;
    if (cycle.ledState(s)) return s;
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
    cycle.tick(now_ms);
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
  ctx.loadProfile();  // before the boot job decides whether a mission resumes: it flies this float
  ctx.log.begin();
  ctx.motion.begin();
  ctx.depth.beginZeroing(now_ms);
  ctx.event("ESPA boot: protocol %u, company %s, controller %s, profile %08lx (%.40s), log %lu record(s)%s%s",
            static_cast<unsigned>(kProtocolVersion), ctx.settings.company, ctx.controller().name(),
            static_cast<unsigned long>(ctx.profile_hash), ctx.profile_source,
            static_cast<unsigned long>(ctx.log.recordCount()), ctx.log.hasUnsentData() ? ", unsent data" : "",
            ctx.log.tornRows() > 0 ? ", torn row skipped" : "");
  impl_->cycle.begin(now_ms);
  ctx.executing = true;
}

void FloatApp::tick(uint32_t now_ms) {
  impl_->tick(now_ms);
}

bool FloatApp::missionHoldsOver() const {
  const mission::Sequencer& seq = impl_->jobs.mission.sequencer();
  return seq.phase() == mission::Phase::SurfaceWait || seq.phase() == mission::Phase::Done;
}

}  // namespace fs::espa
