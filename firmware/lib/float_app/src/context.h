// What ESPA's jobs share: the hardware, the radio link, sensors, motion, the log and settings,
// plus the reporting helpers. One instance, owned by FloatApp; no globals.
#pragma once

#include <cstdarg>
#include <cstdint>

#include "boot_state.h"
#include "control/cascade_controller.h"
#include "control/pid.h"
#include "depth_sensor.h"
#include "float_app/float_app.h"
#include "float_profile.h"
#include "hil_pool.h"
#include "mission_log/mission_log.h"
#include "motion/motion.h"
#include "profile_store.h"
#include "protocol/signals.h"
#include "radio_link.h"
#include "sensor_watch.h"
#include "settings.h"

namespace fs::espa {

class Context {
 public:
  explicit Context(const FloatHardware& hw);

  FloatHardware hw;
  // HIL (hil_pool.h): the core reaches the Bar02 and the radio through these gates, which are the
  // real devices unless the simulated pool is on.
  HilPool hil;
  HilPressure hil_pressure;
  HilRadio hil_radio;
  RadioLink link;
  DepthSensor depth;
  Motion motion;
  mission_log::MissionLog log;
  Settings settings;
  control::PidController pid;
  control::CascadeController cascade;
  SensorWatch sensors;
  BootState boot_state;
  // The float profile (float_profile.h): the stored image (what a reboot flies) and the hashes of
  // it and of the live values (they differ after a CASCADE_TRY experiment).
  ProfileStore profile_store;
  ProfileImage stored_profile;
  uint32_t stored_hash = 0;
  uint32_t profile_hash = 0;              // live: the heartbeat carries it
  char profile_source[120] = "defaults";  // stored | defaults | migrated | refused:<reason>

  uint16_t battery_mv = 0;
  float battery_ma = 0.0f;  // the float's current draw (INA219), last good reading
  bool battery_ma_valid = false;
  bool executing = false;
  uint32_t now_ms = 0;                        // time of the current tick
  GuardEvent guard_event = GuardEvent::None;  // the TOF guard's verdict of this tick
  SensorEvents sensor_events;                 // sensor health transitions of this tick

  // The depth controller used by the mission and the bench commands: the cascade by default
  // (settings.controller), the seed's PID after CONTROLLER_SET pid.
  control::DepthController& controller() { return *controller_; }
  void setController(control::DepthController* c) { controller_ = c != nullptr ? c : &pid; }
  // By name ("pid", "cascade"); false for an unknown name.
  bool selectController(const char* name);
  bool usingCascade() const { return controller_ == &cascade; }
  // The fail-safe syringe position under ice (docs/physics.md 5.5): control::failsafeSinkU, the
  // cascade's own rule (a little heavier than the heavier of its estimated and configured neutral
  // point, so the float sinks slowly), with the cascade's parameters and estimate, whichever flies.
  float safeSinkU() const;
  // The float's configuration in the cascade table that is not the controller's own: the depth
  // geometry (DepthSensor) and the mission stroke time and acceleration (Motion). After each set.
  void applyFloatConfig();

  // Boot: the stored profile (or the old keys, migrated; or the defaults) into the live state.
  void loadProfile();
  // The live values of the fields `set_by` writes (one CASCADE_SET / CONFIG_SET field when `name`
  // is given) into the stored image, written as one record. False when the store refused it.
  bool persistProfile(const char* set_by, const char* name = nullptr);
  // Factory reset: the contract's defaults, live and stored.
  bool resetProfile();
  ProfileImage liveProfile() const { return captureProfile(settings, cascade.params()); }
  void refreshProfileHash();

  uint8_t flags() const;
  ReplyFrame frame(ReplyKind kind, uint16_t seq, const char* text) const;

  // A data packet (JSON or STOP_DATA) that the caller tracks; 0 when the queue is full.
  uint32_t sendData(const char* text, uint32_t retry_window_ms);
  // An event: always on the console and, best effort, as a Log frame to the station.
  void event(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
  // Verbose output (bench logs): console always, radio only in debug mode... or when `forward`.
  void bench(bool forward, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
  void consoleLine(const char* text);
  // A machine signal (protocol/signals.h), beside the event that says it in words: console and, best
  // effort, a Signal frame that ESPB prints verbatim.
  void signal(const char* text);
  // The typed signals ESPA sends (context_signals.cpp).
  void signalBusy(const char* cmd, protocol::BusyState state, const char* job);
  void signalNotCommitted(const char* cmd, uint16_t seq, protocol::NotCommittedWhy why, bool radio);
  void signalSafeAction(protocol::SafeAction action, const char* cause, float u, bool moved);
  void signalBenchBegin(const protocol::BenchBegin& b);
  void signalBenchSample(const protocol::BenchSample& s);
  void signalBenchEnd(const char* test, protocol::BenchResult result);

  // Time text for packets: "H:MM:SS UTC" when synced, else "H:MM:SS FLOAT" (time since boot).
  void timeText(char* out, unsigned cap) const;

 private:
  void vlog(bool radio, const char* fmt, va_list args);
  control::DepthController* controller_ = &cascade;
};

}  // namespace fs::espa
