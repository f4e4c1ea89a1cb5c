// One simulated pool session: the ESPA application (FloatApp) and the ESPB application (BridgeApp),
// joined by the virtual ESP-NOW link, on simulated hardware wired to the plant. Time is simulated:
// step() advances one application tick; nothing here looks at the wall clock, so a run is a pure
// function of its parameters and seed. Ground truth (plant, true piston, true pressure) and the
// firmware's view (what its sensors returned, its believed steps) are recorded side by side.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/actuator.h"
#include "sim/devices.h"
#include "sim/judge.h"
#include "sim/params.h"
#include "sim/plant.h"
#include "sim/radio.h"
#include "sim/sensors.h"

namespace fs::espa {
class FloatApp;
}
namespace fs::espb {
class BridgeApp;
}

namespace fs::sim {

struct HardwareBundle;  // the apps' hardware structs (world.cpp)

struct TruthSample {
  double t_s;
  // ground truth
  double top_m, bottom_m, velocity_m_s, u_true, pressure_mbar, tof_mm, battery_v, ice_force_n, floor_force_n;
  bool link_up;
  // the firmware's view
  double u_believed;
  float pressure_read_mbar;
  uint16_t battery_read_mv;
};

// What a scheduled fault did, for the report.
struct FaultRecord {
  Fault fault;
  double started_s = -1.0;
  double ended_s = -1.0;
  // observations (meaning depends on the kind, see world.cpp)
  uint64_t count = 0;
  double value = 0.0;
  std::string note;
};

struct WorldOptions {
  std::string data_dir;                                       // ESPA's flash (flash/) and NVS (nvs.json)
  bool record_trace = false;                                  // keep TruthSample every loop.truth_sample_s
  std::function<void(const std::string&)> log;                // human event lines (stderr in float-sim)
  bool log_espa_console = true;                               // ESPA's own USB output goes to `log`
  std::function<void(const std::string&)> espa_console_sink;  // raw bytes of ESPA's USB output
  // The float sits dry on the bench (held at the surface, antenna in the air) even once a mission
  // starts: the HIL rehearsal, where ESPA's SIM_ON flies the mission in its own copy of the plant.
  bool dry_bench = false;
};

class World {
 public:
  World(const SimParams& params, WorldOptions options);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  void begin();  // power-up of both boards at t = 0
  void step();   // one application tick (loop.app_tick_ms)
  void runUntil(double t_s) {
    while (nowS() < t_s) step();
  }

  uint64_t nowMs() const { return now_us_ / 1000; }
  double nowS() const { return static_cast<double>(now_us_) * 1e-6; }
  const SimParams& params() const { return p_; }

  SimConsole& stationPort() { return espb_usb_; }  // ESPB's USB serial, the station's side
  SimConsole& espaConsole() { return espa_usb_; }
  const Plant& plant() const { return plant_; }
  Plant& plant() { return plant_; }
  SimStepper& stepper() { return stepper_; }
  const SimBar02& bar02() const { return bar02_; }
  const SimBattery& battery() const { return battery_; }
  const VirtualLink& link() const { return link_; }
  VirtualLink& link() { return link_; }
  const MissionJudge& judge() const { return judge_; }
  const std::vector<TruthSample>& trace() const { return trace_; }
  const std::vector<FaultRecord>& faults() const { return fault_log_; }
  int espaBoots() const { return espa_boots_; }
  double antennaClearanceM() const;
  // Power-cycles ESPA (flash and NVS survive). `tear_bytes` > 0: the power went mid-write, the log's
  // last row loses that many bytes (a torn row, as a LittleFS append cut short leaves).
  void resetEspa(int tear_bytes = 0);
  void powerCutDuringProfileWrite();
  // ESPB is powered by its USB cable: unplugged it is off (hears nothing, says nothing); plugged in
  // again it boots afresh (cached STATUS unknown, seq back at 1).
  void setEspbPowered(bool powered);
  bool espbPowered() const { return espb_ != nullptr; }
  // The mission has begun: the judge starts watching and the ice sheet covers the float once it
  // dives. Called automatically when ESPB prints GO_RECVD or a pre-descent packet.
  void startMission();
  double missionStartS() const { return mission_start_s_; }
  // Fault drills at runtime (the station's Simulator panel): a fault that starts now, as if scheduled;
  // endFaults ends the active windowed faults of that kind (returns how many).
  const FaultRecord& injectFault(Fault fault);
  int endFaults(FaultKind kind);
  // Every GO the float accepted (ESPB printed GO_RECVD): how many, and the last one's time. The truth
  // stream's mission time counts from it, as the float's own time_s does.
  int goCount() const { return go_count_; }
  double lastGoS() const { return last_go_s_; }
  // When the ice sheet was lifted for the recovery (< 0: still there).
  double iceClearedS() const { return ice_cleared_s_; }

 private:
  void log(const std::string& line);
  void clearIce();
  void physicsStep(double dt_s);
  void applyFaults();
  void startFault(FaultRecord& rec);
  void endFault(FaultRecord& rec);
  void sampleTruth();
  void watchContacts();
  void onEspbOutput(const char* data, size_t len);

  SimParams p_;
  WorldOptions opt_;
  uint64_t now_us_ = 0;
  Plant plant_;
  SimStepper stepper_;
  SimTof tof_;
  SimBar02 bar02_;
  SimBattery battery_;
  VirtualLink link_;
  SimConsole espa_usb_;
  SimConsole espb_usb_;
  DirFileStore files_;
  FileKeyValueStore settings_;
  SimRgbLed rgb_;
  SimStatusLed espb_led_;
  SimOtaPortal ota_;
  std::unique_ptr<HardwareBundle> hw_;
  std::unique_ptr<espa::FloatApp> espa_;
  std::unique_ptr<espb::BridgeApp> espb_;
  MissionJudge judge_;
  std::vector<TruthSample> trace_;
  std::vector<FaultRecord> fault_log_;
  double next_truth_s_ = 0.0;
  size_t contacts_begun_ = 0;
  size_t contacts_logged_ = 0;
  int espa_boots_ = 0;
  std::string espa_line_;
  std::string espb_line_;
  double mission_start_s_ = -1.0;
  double ice_cleared_s_ = -1.0;
  int go_count_ = 0;
  double last_go_s_ = -1.0;
};

}  // namespace fs::sim
