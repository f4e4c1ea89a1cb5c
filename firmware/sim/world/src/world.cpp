#include "sim/world.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "bridge/bridge_app.h"
#include "float_app/float_app.h"
#include "float_common.h"

namespace fs::sim {

namespace {
std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}
}  // namespace

// The hardware structs hold references, so they live as long as the apps that use them.
struct HardwareBundle {
  espa::FloatHardware espa;
  espb::BridgeHardware espb;
};

World::World(const SimParams& params, WorldOptions options)
    : p_(params),
      opt_(std::move(options)),
      plant_(params, Rng(params.seed, streamId("plant"))),
      stepper_(params.actuator, Rng(params.seed, streamId("stepper"))),
      tof_(params.actuator, stepper_, Rng(params.seed, streamId("tof"))),
      bar02_(params, Rng(params.seed, streamId("bar02"))),
      battery_(params.battery, PowerModel(params.power, params.actuator), params.power.noise_ma,
               Rng(params.seed, streamId("battery"))),
      link_(params.radio, Rng(params.seed, streamId("radio"))),
      files_((std::filesystem::path(opt_.data_dir) / "flash").string()),
      settings_((std::filesystem::path(opt_.data_dir) / "nvs.json").string()),
      ota_([this](bool open) {
        link_.setEndpointOff(VirtualLink::Espa, open);
        log(open ? "ESPA OTA portal open: ESP-NOW suspended" : "ESPA OTA portal closed: ESP-NOW restored");
      }),
      hw_(new HardwareBundle{{link_.endpoint(VirtualLink::Espa), stepper_, bar02_, tof_, battery_, files_,
                              settings_, rgb_, espa_usb_, &ota_},
                             {link_.endpoint(VirtualLink::Espb), espb_usb_, espb_led_}}),
      judge_(JudgeRules{}) {
  for (const Fault& f : p_.faults) {
    FaultRecord rec;
    rec.fault = f;
    fault_log_.push_back(rec);
  }
  link_.setAntennaClearance(antennaClearanceM());
  espb_usb_.setTap([this](const char* data, size_t len) { onEspbOutput(data, len); });
  plant_.setHeld(p_.pool.held_until_mission || p_.pool.release_at_s >= 0.0);
}

World::~World() = default;

void World::startMission() {
  if (mission_start_s_ >= 0.0) return;
  mission_start_s_ = nowS();
  plant_.allowIce();
  if (plant_.held() && p_.pool.held_until_mission && !opt_.dry_bench) {
    plant_.setHeld(false);
    log("float released into the pool");
  }
  log("mission started: judge watching, ice sheet over the pool once the float dives");
}

void World::onEspbOutput(const char* data, size_t len) {
  espb_line_.append(data, len);
  for (size_t nl; (nl = espb_line_.find('\n')) != std::string::npos;) {
    const std::string line = espb_line_.substr(0, nl);
    espb_line_.erase(0, nl + 1);
    if (line.rfind("GO_RECVD", 0) == 0) {
      ++go_count_;
      last_go_s_ = nowS();
    }
    if (line.rfind("GO_RECVD", 0) == 0 || line.find("\"type\":\"pre_descent\"") != std::string::npos)
      startMission();
    // Back at the surface with data after the mission: recovery, the sheet no longer matters.
    if (mission_start_s_ >= 0.0 && line.rfind(kFloatIdleWithData, 0) == 0 &&
        p_.pool.ice_clear_after_mission && !plant_.iceCleared()) {
      clearIce();
      log("float back with data: the ice sheet no longer applies (recovery)");
    }
  }
  if (espb_line_.size() > 4096) espb_line_.clear();  // no newline in sight: not a line protocol
}

void World::clearIce() {
  plant_.clearIce();
  ice_cleared_s_ = nowS();
}

double World::antennaClearanceM() const {
  return p_.radio.antenna_above_top_m - plant_.topDepthM();
}

void World::log(const std::string& line) {
  if (opt_.log) opt_.log(fmt("[t=%.3f] ", nowS()) + line);
}

void World::begin() {
  espa_ = std::make_unique<espa::FloatApp>(hw_->espa);
  espb_ = std::make_unique<espb::BridgeApp>(hw_->espb);
  espa_boots_ = 1;
  espa_->begin(static_cast<uint32_t>(nowMs()));
  espb_->begin(static_cast<uint32_t>(nowMs()));
  sampleTruth();
}

void World::setEspbPowered(bool powered) {
  if (powered == espbPowered()) return;
  if (!powered) {
    espb_.reset();
    espb_usb_.takeOutput();  // what it had not written yet dies with it
    link_.resetEndpoint(VirtualLink::Espb);
    link_.setEndpointOff(VirtualLink::Espb, true);
    log("ESPB powered off (USB unplugged)");
    return;
  }
  link_.setEndpointOff(VirtualLink::Espb, false);
  espb_usb_.clearInput();
  espb_ = std::make_unique<espb::BridgeApp>(hw_->espb);
  espb_->begin(static_cast<uint32_t>(nowMs()));
  log("ESPB boots (USB plugged in)");
}

void World::resetEspa(int tear_bytes) {
  espa_.reset();
  if (tear_bytes > 0) {
    std::error_code ec;
    const std::filesystem::path log = files_.hostPath(config::FLASH_LOG_PATH);
    const auto size = std::filesystem::file_size(log, ec);
    if (!ec && size > static_cast<uintmax_t>(tear_bytes)) {
      std::filesystem::resize_file(log, size - static_cast<uintmax_t>(tear_bytes), ec);
      if (!ec)
        this->log("ESPA power lost mid-write: the flash log's last row lost " + std::to_string(tear_bytes) +
                  " bytes");
    }
  }
  stepper_.powerCycle();
  link_.resetEndpoint(VirtualLink::Espa);
  espa_usb_.clearInput();
  if (ota_.isOpen()) ota_.close();
  espa_ = std::make_unique<espa::FloatApp>(hw_->espa);
  ++espa_boots_;
  espa_->begin(static_cast<uint32_t>(nowMs()));
  log("ESPA reset (boot " + std::to_string(espa_boots_) + ")");
}

void World::physicsStep(double dt_s) {
  stepper_.advance(dt_s);
  plant_.step(dt_s, stepper_.trueU());
  now_us_ += static_cast<uint64_t>(p_.loop.physics_step_us);
  const double t = nowS();
  const double temp =
      plant_.topDepthM() > -p_.pressure.port_below_top_m ? p_.water.temperature_c : plant_.hullTemperatureC();
  bar02_.advance(t, plant_.topDepthM(), temp);
  tof_.advance(t);
  link_.setAntennaClearance(antennaClearanceM());
  link_.advance(t);
}

void World::step() {
  const int sub = std::max(1, p_.loop.app_tick_ms * 1000 / std::max(1, p_.loop.physics_step_us));
  const double dt = p_.loop.physics_step_us * 1e-6;
  const double piston_mm = stepper_.truePositionMm();
  for (int i = 0; i < sub; ++i) physicsStep(dt);
  const double tick_s = sub * dt;
  if (plant_.held() && p_.pool.release_at_s >= 0.0 && nowS() >= p_.pool.release_at_s && !opt_.dry_bench) {
    plant_.setHeld(false);
    log("float released into the pool");
  }
  PowerState load;
  load.outputs_enabled = stepper_.outputsEnabled();
  load.plunger_m_s = (stepper_.truePositionMm() - piston_mm) / 1000.0 / tick_s;
  load.gauge_pressure_pa = p_.waterDensity() * config::GRAVITY * std::max(0.0, plant_.bottomDepthM());
  battery_.update(nowS(), load);
  applyFaults();
  const uint32_t now_ms = static_cast<uint32_t>(nowMs());
  espa_->tick(now_ms);
  if (settings_.takePowerCut()) powerCutDuringProfileWrite();
  if (espb_) espb_->tick(now_ms);
  const std::string espa_out = espa_usb_.takeOutput();
  if (!espa_out.empty() && opt_.espa_console_sink) opt_.espa_console_sink(espa_out);
  if (opt_.log_espa_console) {
    espa_line_ += espa_out;
    for (size_t nl; (nl = espa_line_.find('\n')) != std::string::npos;) {
      std::string line = espa_line_.substr(0, nl);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      espa_line_.erase(0, nl + 1);
      log("[espa] " + line);
    }
  }
  if (nowS() + 1e-9 >= next_truth_s_) sampleTruth();
  watchContacts();
}

void World::sampleTruth() {
  next_truth_s_ += p_.loop.truth_sample_s;
  if (mission_start_s_ >= 0.0) judge_.sample(nowS(), plant_.topDepthM(), plant_.bottomDepthM());
  // The sheet stays until the firmware's last hold is over (its last judge packet), so every
  // contact up to then counts; then the float comes up to be recovered.
  if (mission_start_s_ >= 0.0 && espa_ && espa_->missionHoldsOver() && p_.pool.ice_clear_after_mission &&
      !plant_.iceCleared()) {
    clearIce();
    log("last hold over: the ice sheet no longer applies (recovery)");
  }
  if (!opt_.record_trace) return;
  trace_.push_back(TruthSample{nowS(), plant_.topDepthM(), plant_.bottomDepthM(), plant_.velocityMS(),
                               stepper_.trueU(), bar02_.truePressureMbar(plant_.topDepthM()),
                               tof_.trueDistanceMm(), battery_.trueVolts(), plant_.iceForceN(),
                               plant_.floorForceN(), link_.up(), stepper_.believedU(), bar02_.lastReadMbar(),
                               battery_.lastReadMv()});
}

void World::watchContacts() {
  const auto& c = plant_.contacts();
  auto name = [](const ContactEvent& ev) {
    return std::string(ev.surface == ContactSurface::Ice ? "ICE" : "FLOOR");
  };
  for (; contacts_begun_ < c.size(); ++contacts_begun_)
    log(name(c[contacts_begun_]) +
        fmt(" contact begins, impact %.3f m/s", c[contacts_begun_].impact_speed_m_s));
  // A contact is over once no bounce can merge into it any more.
  while (contacts_logged_ < c.size()) {
    const ContactEvent& ev = c[contacts_logged_];
    if (ev.end_s < 0.0 || nowS() - ev.end_s < kContactMergeS) return;
    log(name(ev) +
        fmt(" contact ended after %.2f s, max force %.2f N, max penetration %.4f m", ev.end_s - ev.start_s,
            ev.max_force_n, ev.max_penetration_m) +
        " (" + std::to_string(ev.touches) + " touch(es))");
    ++contacts_logged_;
  }
}

// The armed profile_power_cut fired inside ESPA's tick: its write was torn; the power is gone, so ESPA
// boots again (after the tick, not inside it).
void World::powerCutDuringProfileWrite() {
  for (FaultRecord& rec : fault_log_) {
    if (rec.fault.kind != FaultKind::ProfilePowerCut || rec.started_s < 0.0 || rec.ended_s >= 0.0) continue;
    ++rec.count;
    rec.ended_s = nowS();
  }
  log("ESPA power lost while writing its float profile (" + settings_.lastTear() + ")");
  resetEspa();
}

void World::startFault(FaultRecord& rec) {
  rec.started_s = nowS();
  const Fault& f = rec.fault;
  log(std::string("fault ") + faultName(f.kind) + " begins" +
      fmt(" (duration %.1f s, value %g)", f.duration_s, f.value));
  switch (f.kind) {
    case FaultKind::LinkDrop:
      rec.value = static_cast<double>(link_.stats().attempts_lost_fault);
      link_.setFaultDown(true);
      break;
    case FaultKind::SerialClose:
      rec.value = static_cast<double>(espb_usb_.bytesDropped());
      espb_usb_.setClosed(true);
      break;
    case FaultKind::EspaReset:
      resetEspa(static_cast<int>(f.value));  // value: bytes torn off the log's last row
      rec.count = static_cast<uint64_t>(espa_boots_);
      rec.ended_s = nowS();
      break;
    case FaultKind::PressureStick:
      rec.value = static_cast<double>(bar02_.stuckReads());
      bar02_.setStuck(true);
      break;
    case FaultKind::LoseSteps:
      rec.value = static_cast<double>(stepper_.injectedLosses());
      stepper_.loseSteps(static_cast<int64_t>(std::llround(f.value)));
      rec.ended_s = nowS();
      break;
    case FaultKind::BatterySag:
      battery_.setExtraSagV(f.value);
      rec.value = 65535.0;
      break;
    case FaultKind::PressureInvalid:
      rec.value = static_cast<double>(bar02_.failedReads());
      bar02_.setFailing(true);
      break;
    case FaultKind::TofDropout:
      rec.value = static_cast<double>(tof_.failedReads());
      tof_.setFailing(true);
      break;
    case FaultKind::ProfilePowerCut:
      settings_.tearNextPut("fp_", static_cast<size_t>(std::max(0.0, f.value)));
      break;
    case FaultKind::Retrieve:
      // Out from under the ice through the hole: no ice contact, antenna in the air.
      plant_.clearIce();
      plant_.setState(-0.05, 0.0);
      plant_.setHeld(true);
      rec.ended_s = nowS();
      break;
  }
}

void World::endFault(FaultRecord& rec) {
  rec.ended_s = nowS();
  log(std::string("fault ") + faultName(rec.fault.kind) + " ends");
  switch (rec.fault.kind) {
    case FaultKind::LinkDrop:
      link_.setFaultDown(false);
      break;
    case FaultKind::SerialClose:
      espb_usb_.setClosed(false);
      break;
    case FaultKind::PressureStick:
      bar02_.setStuck(false);
      break;
    case FaultKind::BatterySag:
      battery_.setExtraSagV(0.0);
      break;
    case FaultKind::PressureInvalid:
      bar02_.setFailing(false);
      break;
    case FaultKind::TofDropout:
      tof_.setFailing(false);
      break;
    case FaultKind::EspaReset:
    case FaultKind::LoseSteps:
    case FaultKind::Retrieve:
      break;
    case FaultKind::ProfilePowerCut:
      settings_.tearNextPut("", 0, false);  // ended before it fired: disarmed
      break;
  }
}

const FaultRecord& World::injectFault(Fault fault) {
  fault.at_s = nowS();
  FaultRecord rec;
  rec.fault = fault;
  fault_log_.push_back(rec);
  startFault(fault_log_.back());
  return fault_log_.back();
}

int World::endFaults(FaultKind kind) {
  int ended = 0;
  for (FaultRecord& rec : fault_log_) {
    if (rec.fault.kind != kind || rec.started_s < 0.0 || rec.ended_s >= 0.0) continue;
    endFault(rec);
    ++ended;
  }
  return ended;
}

// Observations: link_drop count = attempts lost to the fault; serial_close count = bytes dropped;
// espa_reset count = ESPA boots so far; pressure_stick count = reads that returned the frozen value;
// lose_steps count = steps that did not move the piston; pressure_invalid / tof_dropout count = reads
// that failed; battery_sag value = lowest mV the firmware
// read during the sag.
void World::applyFaults() {
  const double t = nowS();
  for (FaultRecord& rec : fault_log_) {
    const Fault& f = rec.fault;
    if (rec.started_s < 0.0 && t >= f.at_s) startFault(rec);
    if (rec.started_s < 0.0) continue;
    const bool windowed = f.kind != FaultKind::EspaReset && f.kind != FaultKind::LoseSteps &&
                          f.kind != FaultKind::Retrieve && f.kind != FaultKind::ProfilePowerCut;
    const bool active = rec.ended_s < 0.0;
    switch (f.kind) {
      case FaultKind::LinkDrop:
        if (active) rec.count = link_.stats().attempts_lost_fault - static_cast<uint64_t>(rec.value);
        break;
      case FaultKind::SerialClose:
        if (active) rec.count = espb_usb_.bytesDropped() - static_cast<uint64_t>(rec.value);
        break;
      case FaultKind::PressureStick:
        if (active) rec.count = bar02_.stuckReads() - static_cast<uint64_t>(rec.value);
        break;
      case FaultKind::LoseSteps:
        rec.count = static_cast<uint64_t>(stepper_.injectedLosses()) - static_cast<uint64_t>(rec.value);
        break;
      case FaultKind::BatterySag:
        if (active && battery_.lastReadMv() > 0)
          rec.value = std::min(rec.value, static_cast<double>(battery_.lastReadMv()));
        break;
      case FaultKind::PressureInvalid:
        if (active) rec.count = bar02_.failedReads() - static_cast<uint64_t>(rec.value);
        break;
      case FaultKind::TofDropout:
        if (active) rec.count = tof_.failedReads() - static_cast<uint64_t>(rec.value);
        break;
      case FaultKind::EspaReset:
      case FaultKind::Retrieve:
      case FaultKind::ProfilePowerCut:
        break;
    }
    if (windowed && active && f.duration_s > 0.0 && t >= f.at_s + f.duration_s) endFault(rec);
  }
}

}  // namespace fs::sim
