// ESPA's RGB LED states (seed LEDState table) and their patterns. ESPB's FloatLEDState is separate
// (float_common.h): the boards signal different things.
#pragma once

#include <cstdint>

namespace fs::espa {

enum class LEDState : uint8_t {
  INIT,            // green solid (boot)
  IDLE,            // green solid
  IDLE_WITH_DATA,  // green blink 500 ms
  LOW_BATTERY,     // red solid (below BATT_THRESH_MV, idle)
  ERROR,           // red blink 500 ms (emergency stop latched, homing failed)
  PROFILE,         // blue solid (non-PID mission phase: pre-descent, surface wait)
  AUTO_MODE,       // yellow blink 750 ms (idle, Auto Mode armed)
  HOMING,          // purple blink 500 ms
  MOTOR_MOVING,    // purple solid (bench moves, balance)
  PID_CONTROL,     // cyan blink 600 ms
  COMMUNICATION,   // white solid (awaiting an ACK's delivery)
  OTA_MODE,        // orange blink 500 ms
  OFF,
};

struct Rgb {
  uint8_t r, g, b;
};

// The colour to show at `now_ms` (blinking states alternate colour / off each half period).
Rgb ledColour(LEDState s, uint32_t now_ms);
// HIL mode: every kHilMarkPeriodMs the LED shows magenta for kHilMarkMs over whatever state it
// shows, so anyone at the bench sees the depth is simulated.
inline constexpr uint32_t kHilMarkPeriodMs = 2000;
inline constexpr uint32_t kHilMarkMs = 250;
inline constexpr Rgb kHilMarkColour{255, 0, 255};
Rgb withHilMark(Rgb state_colour, uint32_t now_ms);
const char* ledName(LEDState s);

}  // namespace fs::espa
