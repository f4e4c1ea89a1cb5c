#include "manual_keyboard/manual_keyboard.h"

#include <cstdarg>
#include <cstdio>

#include "config.h"

namespace fs::bench {

namespace {
constexpr char kEsc = 0x1b;

// Wrap-safe "a is at or after b" for millisecond timestamps.
bool reached(uint32_t now_ms, uint32_t when_ms) {
  return static_cast<int32_t>(now_ms - when_ms) >= 0;
}

double stepsToMm(int32_t steps) {
  return steps / config::STEPS_PER_MM;
}
}  // namespace

ManualKeyboard::ManualKeyboard(hal::Console& console, hal::Stepper& stepper, hal::RangeSensor& range,
                               const ManualKeyboardConfig& settings)
    : console_(console), stepper_(stepper), range_(range), config_(settings) {}

int32_t ManualKeyboard::centrePosition() {
  return config::uToMotorPos(0.5f);
}

void ManualKeyboard::begin(uint32_t now_ms) {
  stepper_.forceStop();
  stepper_.setPosition(centrePosition());
  stepper_.setSpeedHz(config_.speed_hz);
  stepper_.setAcceleration(config_.acceleration);
  next_report_ms_ = now_ms;
  printf("espA_manual_keyboard: NO HOMING. Logical position set to the centre (%ld steps).\n",
         static_cast<long>(centrePosition()));
  const int32_t half = centrePosition() - config::uToMotorPos(0.0f);
  printf("Each direction can travel %.1f mm from here. Use only with the mechanism in a safe position.\n",
         stepsToMm(half < 0 ? -half : half));
  printHelp();
}

void ManualKeyboard::tick(uint32_t now_ms) {
  char buf[32];
  size_t n;
  while ((n = console_.read(buf, sizeof(buf))) > 0) {
    for (size_t i = 0; i < n; ++i) handle(decode(buf[i]), buf[i], now_ms);
  }

  pollRange(now_ms);

  if (motion_ != Motion::Still) {
    if (reached(now_ms, hold_until_ms_)) {
      stopMotion("key released");
    } else if (!stepper_.isRunning()) {
      motion_ = Motion::Still;
      printf("limit: logical end of travel reached, pos=%ld\n", static_cast<long>(stepper_.position()));
    } else if (reached(now_ms, next_report_ms_)) {
      next_report_ms_ = now_ms + config_.report_period_ms;
      printf("pos=%ld ", static_cast<long>(stepper_.position()));
      printTof(now_ms);
    }
  }
}

ManualKeyboard::Key ManualKeyboard::decode(char c) {
  switch (escape_) {
    case Escape::Esc:
      escape_ = (c == '[' || c == 'O') ? Escape::Sequence : Escape::None;
      return Key::Ignored;
    case Escape::Sequence:
      // Parameters and intermediates (0x20-0x3F) continue the sequence; a final byte ends it.
      if (c >= 0x20 && c <= 0x3F) return Key::Ignored;
      escape_ = Escape::None;
      if (c == 'A') return Key::Up;
      if (c == 'B') return Key::Down;
      return Key::Ignored;  // left/right, function keys
    case Escape::None:
      break;
  }
  switch (c) {
    case kEsc:
      escape_ = Escape::Esc;
      return Key::Ignored;
    case 'w':
    case 'W':
      return Key::Up;
    case 's':
    case 'S':
      return Key::Down;
    case ' ':
    case 'x':
    case 'X':
      return Key::Stop;
    case 'p':
    case 'P':
      return Key::Position;
    case 't':
    case 'T':
      return Key::Tof;
    case 'h':
    case 'H':
    case '?':
      return Key::Help;
    case '\r':
    case '\n':
      return Key::Ignored;
    default:
      return Key::Unknown;
  }
}

void ManualKeyboard::handle(Key key, char c, uint32_t now_ms) {
  switch (key) {
    case Key::Up:
      startOrHold(Motion::Up, now_ms);
      break;
    case Key::Down:
      startOrHold(Motion::Down, now_ms);
      break;
    case Key::Stop:
      stepper_.forceStop();
      stepper_.disableOutputs();
      motion_ = Motion::Still;
      printf("stop: motor stopped, outputs disabled, pos=%ld\n", static_cast<long>(stepper_.position()));
      break;
    case Key::Position: {
      const int32_t pos = stepper_.position();
      printf("pos=%ld steps (%+.2f mm from the start centre)\n", static_cast<long>(pos),
             stepsToMm(pos - centrePosition()));
      break;
    }
    case Key::Tof:
      tof_requested_ = true;
      tof_deadline_ms_ = now_ms + config_.tof_wait_ms;
      break;
    case Key::Help:
      printHelp();
      break;
    case Key::Unknown:
      if (c >= 0x20 && c < 0x7f) {
        printf("unknown key '%c' (h for help)\n", c);
      } else {
        printf("unknown key 0x%02x (h for help)\n", static_cast<unsigned>(static_cast<unsigned char>(c)));
      }
      break;
    case Key::None:
    case Key::Ignored:
      break;
  }
}

void ManualKeyboard::startOrHold(Motion direction, uint32_t now_ms) {
  if (motion_ == direction) {
    const uint32_t extended = now_ms + config_.repeat_hold_ms;
    if (reached(extended, hold_until_ms_)) hold_until_ms_ = extended;
    return;
  }
  // Toward home is u = 0 (piston in, floats); toward extension u = 1. config.h owns the sign.
  const int32_t target = config::uToMotorPos(direction == Motion::Up ? 0.0f : 1.0f);
  if (stepper_.position() == target) {
    printf("limit: already at the logical %s end, pos=%ld\n", direction == Motion::Up ? "home" : "extension",
           static_cast<long>(target));
    return;
  }
  stepper_.setSpeedHz(config_.speed_hz);
  stepper_.setAcceleration(config_.acceleration);
  stepper_.enableOutputs();
  stepper_.moveTo(target);  // retargets (decelerates and reverses) if moving the other way
  motion_ = direction;
  hold_until_ms_ = now_ms + config_.first_press_hold_ms;
  next_report_ms_ = now_ms + config_.report_period_ms;
  printf("move: %s\n", direction == Motion::Up ? "up (toward home)" : "down (toward extension)");
}

void ManualKeyboard::stopMotion(const char* why) {
  stepper_.forceStop();
  motion_ = Motion::Still;
  printf("stop: %s, pos=%ld\n", why, static_cast<long>(stepper_.position()));
}

void ManualKeyboard::pollRange(uint32_t now_ms) {
  uint16_t mm = 0;
  const bool fresh = range_.readMm(mm);
  if (fresh) {
    have_tof_ = true;
    tof_mm_ = mm;
    tof_at_ms_ = now_ms;
  }
  if (!tof_requested_) return;
  if (fresh) {
    tof_requested_ = false;
    printf("tof=%u mm\n", static_cast<unsigned>(mm));
  } else if (reached(now_ms, tof_deadline_ms_)) {
    tof_requested_ = false;
    printf("tof: no valid reading within %lu ms (sensor absent or no target in the central zones)\n",
           static_cast<unsigned long>(config_.tof_wait_ms));
  }
}

void ManualKeyboard::printTof(uint32_t now_ms) {
  if (have_tof_ && now_ms - tof_at_ms_ <= config_.tof_stale_ms) {
    printf("tof=%u mm\n", static_cast<unsigned>(tof_mm_));
  } else {
    printf("tof=-- mm\n");
  }
}

void ManualKeyboard::printHelp() {
  printf(
      "keys: w/up = hold to move up (toward home)  s/down = hold to move down (toward extension)\n"
      "      space/x = stop and disable outputs  p = position  t = TOF reading  h/? = this help\n");
}

void ManualKeyboard::printf(const char* fmt, ...) {
  char line[200];
  va_list args;
  va_start(args, fmt);
  const int n = std::vsnprintf(line, sizeof(line), fmt, args);
  va_end(args);
  if (n <= 0) return;
  const size_t len = static_cast<size_t>(n) < sizeof(line) ? static_cast<size_t>(n) : sizeof(line) - 1;
  console_.write(line, len);
}

}  // namespace fs::bench
