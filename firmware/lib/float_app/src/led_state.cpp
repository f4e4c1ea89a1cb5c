#include "led_state.h"

namespace fs::espa {
namespace {

struct Pattern {
  Rgb colour;
  uint32_t blink_ms;  // full period; 0 = solid
};

Pattern patternOf(LEDState s) {
  switch (s) {
    case LEDState::INIT:
    case LEDState::IDLE:
      return {{0, 255, 0}, 0};
    case LEDState::IDLE_WITH_DATA:
      return {{0, 255, 0}, 1000};
    case LEDState::LOW_BATTERY:
      return {{255, 0, 0}, 0};
    case LEDState::ERROR:
      return {{255, 0, 0}, 1000};
    case LEDState::PROFILE:
      return {{0, 0, 255}, 0};
    case LEDState::AUTO_MODE:
      return {{255, 180, 0}, 1500};
    case LEDState::HOMING:
      return {{160, 0, 255}, 1000};
    case LEDState::MOTOR_MOVING:
      return {{160, 0, 255}, 0};
    case LEDState::PID_CONTROL:
      return {{0, 255, 255}, 1200};
    case LEDState::COMMUNICATION:
      return {{255, 255, 255}, 0};
    case LEDState::OTA_MODE:
      return {{255, 80, 0}, 1000};
    case LEDState::OFF:
      return {{0, 0, 0}, 0};
  }
  return {{0, 0, 0}, 0};
}

}  // namespace

Rgb ledColour(LEDState s, uint32_t now_ms) {
  const Pattern p = patternOf(s);
  if (p.blink_ms == 0) return p.colour;
  return (now_ms % p.blink_ms) < p.blink_ms / 2 ? p.colour : Rgb{0, 0, 0};
}

Rgb withHilMark(Rgb state_colour, uint32_t now_ms) {
  return now_ms % kHilMarkPeriodMs < kHilMarkMs ? kHilMarkColour : state_colour;
}

const char* ledName(LEDState s) {
  switch (s) {
    case LEDState::INIT:
      return "INIT";
    case LEDState::IDLE:
      return "IDLE";
    case LEDState::IDLE_WITH_DATA:
      return "IDLE_WITH_DATA";
    case LEDState::LOW_BATTERY:
      return "LOW_BATTERY";
    case LEDState::ERROR:
      return "ERROR";
    case LEDState::PROFILE:
      return "PROFILE";
    case LEDState::AUTO_MODE:
      return "AUTO_MODE";
    case LEDState::HOMING:
      return "HOMING";
    case LEDState::MOTOR_MOVING:
      return "MOTOR_MOVING";
    case LEDState::PID_CONTROL:
      return "PID_CONTROL";
    case LEDState::COMMUNICATION:
      return "COMMUNICATION";
    case LEDState::OTA_MODE:
      return "OTA_MODE";
    case LEDState::OFF:
      return "OFF";
  }
  return "?";
}

}  // namespace fs::espa
