// The espA_manual_keyboard bench firmware's logic: move the syringe motor from a serial terminal
// without homing. Portable (console, stepper and TOF behind the hal), ticked with the current time.
//
// Keys: w / up arrow hold = toward home (u = 0, floats); s / down arrow hold = toward extension
// (u = 1, sinks); space / x = stop at once and disable the outputs; p = position; t = one TOF
// reading; h / ? = help.
//
// No homing: begin() declares the current position to be the centre of the travel, so each
// direction can run at most half the travel from where the piston stood at power-on. A move lasts
// while the key repeats: the first press holds for first_press_hold_ms (longer than a terminal's
// auto-repeat delay), each repeat extends it by repeat_hold_ms, and then the motor force-stops.
#pragma once

#include <cstddef>
#include <cstdint>

#include "config.h"
#include "hal/console.h"
#include "hal/sensors.h"
#include "hal/stepper.h"

namespace fs::bench {

struct ManualKeyboardConfig {
  uint32_t speed_hz = 1000;  // ~1.5 mm/s of piston travel: slow enough to react on the bench
  uint32_t acceleration = config::MOTOR_ACCEL;
  uint32_t first_press_hold_ms = 750;  // > typical auto-repeat delays (250-660 ms)
  uint32_t repeat_hold_ms = 150;       // several repeat intervals (30-40 ms) of slack
  uint32_t report_period_ms = 250;     // position + TOF while moving
  uint32_t tof_wait_ms = 500;          // how long 't' waits for a fresh frame
  uint32_t tof_stale_ms = 500;         // older readings print as "--"
};

class ManualKeyboard {
 public:
  ManualKeyboard(hal::Console& console, hal::Stepper& stepper, hal::RangeSensor& range,
                 const ManualKeyboardConfig& settings = ManualKeyboardConfig{});

  void begin(uint32_t now_ms);
  void tick(uint32_t now_ms);

  // The logical position begin() assigned: the middle of the usable travel.
  static int32_t centrePosition();

 private:
  enum class Key : uint8_t { None, Up, Down, Stop, Position, Tof, Help, Ignored, Unknown };
  enum class Motion : int8_t { Still = 0, Up = -1, Down = 1 };
  enum class Escape : uint8_t { None, Esc, Sequence };

  Key decode(char c);
  void handle(Key key, char c, uint32_t now_ms);
  void startOrHold(Motion direction, uint32_t now_ms);
  void stopMotion(const char* why);
  void pollRange(uint32_t now_ms);
  void printf(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
  void printHelp();
  void printTof(uint32_t now_ms);

  hal::Console& console_;
  hal::Stepper& stepper_;
  hal::RangeSensor& range_;
  ManualKeyboardConfig config_;

  Escape escape_ = Escape::None;
  Motion motion_ = Motion::Still;
  uint32_t hold_until_ms_ = 0;
  uint32_t next_report_ms_ = 0;

  bool have_tof_ = false;
  uint16_t tof_mm_ = 0;
  uint32_t tof_at_ms_ = 0;
  bool tof_requested_ = false;
  uint32_t tof_deadline_ms_ = 0;
};

}  // namespace fs::bench
